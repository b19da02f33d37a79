// temos_net.cpp: the torch-free half of the network description: tensor names, shapes, counts.
#include "model/temos_net.h"

#include <cmath>
#include <cstdio>

#include "motion/error.h"

namespace tv {
namespace {

void add(std::vector<TensorSpec>& out, std::string name, std::vector<int64_t> shape) {
    out.push_back({std::move(name), std::move(shape), DType::kF32});
}

void add_linear(std::vector<TensorSpec>& out, const std::string& prefix, int64_t out_f, int64_t in_f) {
    add(out, prefix + ".weight", {out_f, in_f});
    add(out, prefix + ".bias", {out_f});
}

void add_norm(std::vector<TensorSpec>& out, const std::string& prefix, int64_t d) {
    add(out, prefix + ".weight", {d});
    add(out, prefix + ".bias", {d});
}

void add_attention(std::vector<TensorSpec>& out, const std::string& prefix, int64_t d) {
    add(out, prefix + ".in_proj_weight", {3 * d, d});
    add(out, prefix + ".in_proj_bias", {3 * d});
    add_linear(out, prefix + ".out_proj", d, d);
}

void add_encoder_layers(std::vector<TensorSpec>& out, const std::string& prefix, const TemosArch& a) {
    for (int64_t l = 0; l < a.num_layers; ++l) {
        const std::string p = prefix + ".layers." + std::to_string(l);
        add_attention(out, p + ".self_attn", a.latent_dim);
        add_linear(out, p + ".linear1", a.ff_size, a.latent_dim);
        add_linear(out, p + ".linear2", a.latent_dim, a.ff_size);
        add_norm(out, p + ".norm1", a.latent_dim);
        add_norm(out, p + ".norm2", a.latent_dim);
    }
}

void add_distilbert(std::vector<TensorSpec>& out, const std::string& prefix, const DistilBertConfig& b) {
    add(out, prefix + ".embeddings.word_embeddings.weight", {b.vocab_size, b.dim});
    add(out, prefix + ".embeddings.position_embeddings.weight", {b.max_positions, b.dim});
    add_norm(out, prefix + ".embeddings.LayerNorm", b.dim);
    for (int64_t l = 0; l < b.num_layers; ++l) {
        const std::string p = prefix + ".transformer.layer." + std::to_string(l);
        for (const char* lin : {"q_lin", "k_lin", "v_lin", "out_lin"})
            add_linear(out, p + ".attention." + lin, b.dim, b.dim);
        add_norm(out, p + ".sa_layer_norm", b.dim);
        add_linear(out, p + ".ffn.lin1", b.hidden_dim, b.dim);
        add_linear(out, p + ".ffn.lin2", b.dim, b.hidden_dim);
        add_norm(out, p + ".output_layer_norm", b.dim);
    }
}

int64_t count(const std::vector<TensorSpec>& tensors, const std::string& prefix) {
    int64_t n = 0;
    for (const auto& t : tensors) {
        if (t.name.compare(0, prefix.size(), prefix) != 0) continue;
        int64_t k = 1;
        for (int64_t s : t.shape) k *= s;
        n += k;
    }
    return n;
}

}  // namespace

TemosArch temos_arch_from_config(const BundleConfig& c) {
    const auto& a = c.architecture;
    TemosArch t;
    auto fail = [](const std::string& msg) { throw InputError("config.json: " + msg); };
    if (a.latent_dim <= 0 || a.num_heads <= 0 || a.latent_dim % a.num_heads != 0)
        fail("field 'architecture.latent_dim' (" + std::to_string(a.latent_dim) +
             ") must be a positive multiple of 'architecture.num_heads' (" + std::to_string(a.num_heads) + ")");
    if (a.activation != "gelu" && a.activation != "relu")
        fail("field 'architecture.activation': \"gelu\" or \"relu\", got \"" + a.activation + "\"");
    t.activation = a.activation;
    t.latent_dim = a.latent_dim;
    t.ff_size = a.ff_size;
    t.num_layers = a.num_layers;
    t.num_heads = a.num_heads;
    t.dropout = a.dropout;
    t.nfeats = a.nfeats;
    t.max_positions = a.max_frames;
    t.decoder_query_tempo = a.decoder_queries == "latent_film_tempo";
    t.decoder_query_film = a.decoder_queries == "latent_film" || t.decoder_query_tempo;
    t.decoder_tempo_range = a.decoder_tempo_range;
    t.text_kind = text_encoder_kind_name(c.text_encoder.kind);
    if (c.text_encoder.kind == TextEncoderKind::kDistilBert) {
        const auto& d = c.text_encoder.distilbert;
        if (d.dim % d.num_heads != 0) fail("field 'text_encoder.distilbert.dim' must be a multiple of num_heads");
        t.bert = d;
        t.text_width = d.dim;
    } else {
        t.text_width = c.text_encoder.glove.dim;
    }
    return t;
}

std::string decoder_queries_description(const TemosArch& a) {
    if (!a.decoder_query_film) return "";
    std::string s = ", decoder queries modulated by the latent";
    if (!a.decoder_query_tempo) return s;
    s += " at a tempo it sets";
    if (a.decoder_tempo_range != ArchitectureConfig::kDecoderTempoRangeDefault) {
        char range[64];
        std::snprintf(range, sizeof range, " (%.3g..%.3gx)", 1.0 / a.decoder_tempo_range, a.decoder_tempo_range);
        s += range;
    }
    return s;
}

std::vector<TensorSpec> temos_expected_tensors(const TemosArch& a, bool include_text_backbone) {
    std::vector<TensorSpec> out;
    if (include_text_backbone && a.text_kind == "distilbert") add_distilbert(out, "textencoder.text_model", a.bert);
    add_linear(out, "textencoder.projection.1", a.latent_dim, a.text_width);
    add(out, "textencoder.mu_token", {a.latent_dim});
    add(out, "textencoder.logvar_token", {a.latent_dim});
    add_encoder_layers(out, "textencoder.seqTransEncoder", a);

    add_linear(out, "motionencoder.skel_embedding", a.latent_dim, a.nfeats);
    add(out, "motionencoder.mu_token", {a.latent_dim});
    add(out, "motionencoder.logvar_token", {a.latent_dim});
    add_encoder_layers(out, "motionencoder.seqTransEncoder", a);

    for (int64_t l = 0; l < a.num_layers; ++l) {
        const std::string p = "motiondecoder.seqTransDecoder.layers." + std::to_string(l);
        add_attention(out, p + ".self_attn", a.latent_dim);
        add_attention(out, p + ".multihead_attn", a.latent_dim);
        add_linear(out, p + ".linear1", a.ff_size, a.latent_dim);
        add_linear(out, p + ".linear2", a.latent_dim, a.ff_size);
        add_norm(out, p + ".norm1", a.latent_dim);
        add_norm(out, p + ".norm2", a.latent_dim);
        add_norm(out, p + ".norm3", a.latent_dim);
    }
    add_linear(out, "motiondecoder.final_layer", a.nfeats, a.latent_dim);
    if (a.decoder_query_film) add_linear(out, "motiondecoder.query_film", 2 * a.latent_dim, a.latent_dim);
    if (a.decoder_query_tempo) add_linear(out, "motiondecoder.query_tempo", 1, a.latent_dim);
    return out;
}

TemosParamCounts temos_param_counts(const TemosArch& a) {
    TemosArch bert_arch = a;
    bert_arch.text_kind = "distilbert";
    const auto all = temos_expected_tensors(bert_arch, true);
    TemosParamCounts c;
    c.encoder_layer = count(all, "textencoder.seqTransEncoder.layers.0.");
    c.decoder_layer = count(all, "motiondecoder.seqTransDecoder.layers.0.");
    c.text_backbone = a.text_kind == "distilbert" ? count(all, "textencoder.text_model.") : 0;
    c.text_head = count(all, "textencoder.") - count(all, "textencoder.text_model.");
    c.motion_encoder = count(all, "motionencoder.");
    c.motion_decoder = count(all, "motiondecoder.");
    c.trainable = c.text_head + c.motion_encoder + c.motion_decoder;
    return c;
}

float temos_positional_encoding(int64_t position, int64_t channel, int64_t d_model) {
    const int64_t i = channel / 2;
    // Same float32 arithmetic as the release: div_term = exp(arange(0, d, 2) * (-ln(10000) / d)).
    const float div = std::exp(static_cast<float>(2 * i) * (-std::log(10000.0f) / static_cast<float>(d_model)));
    const float angle = static_cast<float>(position) * div;
    return channel % 2 == 0 ? std::sin(angle) : std::cos(angle);
}

}  // namespace tv
