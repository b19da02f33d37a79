// glove_backbone.cpp: the frozen GloVe lookup backbone (see glove_backbone.h).
// One of the few torch translation units of model/; kept small on purpose.
#include "model/glove_backbone.h"

#include <mutex>

#include "model/bundle.h"
#include "model/temos.h"
#include "motion/error.h"

namespace tv::net {

torch::Tensor GloveBackboneImpl::forward(const torch::Tensor& ids, const torch::Tensor& valid) {
    if (!table_.defined()) throw std::runtime_error("glove backbone: the word table was not set");
    torch::NoGradGuard no_grad;
    const auto B = ids.size(0), L = ids.size(1);
    auto out = table_.index_select(0, ids.reshape({-1}).clamp(0, table_.size(0) - 1)).view({B, L, width_});
    if (valid.defined()) out = out * valid.unsqueeze(-1).to(out.scalar_type());
    return out;
}

void GloveBackboneImpl::set_table(torch::Tensor table) {
    if (table.dim() != 2 || table.size(1) != width_)
        throw InputError("glove table: expected [V, " + std::to_string(width_) + "] vectors");
    table_ = table.to(torch::kFloat32).contiguous();
}

torch::Tensor glove_table_tensor(const GloveTable& table) {
    return torch::from_blob(const_cast<float*>(table.vectors().data()), {table.size(), kGloveDim}, torch::kFloat32)
        .clone();
}

void set_glove_table(TextBackboneImpl& backbone, const GloveTable& table) {
    auto* glove = dynamic_cast<GloveBackboneImpl*>(&backbone);
    if (!glove) throw InputError("text encoder: the network's backbone is not of kind 'glove'");
    glove->set_table(glove_table_tensor(table));
}

namespace {

// The bundle's word table, checked against config.json's text_encoder.glove.vocab_size.
GloveTable load_bundle_table(const ModelBundle& bundle) {
    const std::string vocab = bundle.file_for_role(kGloveVocabRole);
    GloveTable table = GloveTable::load(vocab, bundle.file_for_role(kGloveVectorsRole));
    const int expected = bundle.config.text_encoder.glove.vocab_size;
    if (table.size() != expected)
        throw InputError(bundle.file("config.json") + ": text_encoder.glove.vocab_size is " + std::to_string(expected) +
                         ", but " + vocab + " has " + std::to_string(table.size()) + " words");
    return table;
}

}  // namespace

void register_glove_backbone() {
    static std::once_flag once;
    std::call_once(once, [] {
        TextEncoderKindHooks hooks;
        hooks.make_backbone = [](const TemosArch& arch) -> std::shared_ptr<TextBackboneImpl> {
            return std::make_shared<GloveBackboneImpl>(arch.text_width);
        };
        hooks.make_tokenizer = [](const ModelBundle& bundle) -> std::function<TextTokens(const std::string&)> {
            auto table = std::make_shared<GloveTable>(load_bundle_table(bundle));
            return [table](const std::string& text) {
                const GloveEncoding enc = table->encode_or_throw(text);
                TextTokens t;
                t.ids = enc.ids;
                t.tokens = enc.words;
                t.unknown_words = enc.unknown;
                return t;
            };
        };
        hooks.load_backbone_files = [](TextBackboneImpl& backbone, const ModelBundle& bundle) {
            set_glove_table(backbone, load_bundle_table(bundle));
        };
        register_text_encoder_kind("glove", hooks);
    });
}

// Registered at start-up too, so any program that links this file knows the kind; callers that
// cannot rely on static initialisation of a static library call register_glove_backbone().
namespace {
[[maybe_unused]] const bool kRegistered = (register_glove_backbone(), true);
}  // namespace

}  // namespace tv::net
