// temos_net_torch.cpp: the TEMOS network's LibTorch modules (see temos_net_torch.h).
#include "model/temos_net_torch.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>

#include "model/tokenizer.h"
#include "motion/error.h"

namespace tv::net {

torch::Tensor positional_encoding_table(int64_t rows, int64_t d) {
    static std::mutex mutex;
    static std::map<std::pair<int64_t, int64_t>, torch::Tensor> cache;
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find({rows, d});
    if (it != cache.end()) return it->second;
    torch::NoGradGuard no_grad;
    auto pe = sinusoidal_encoding(torch::arange(rows, torch::kFloat32), d);
    cache[{rows, d}] = pe;
    return pe;
}

torch::Tensor sinusoidal_encoding(const torch::Tensor& positions, int64_t d) {
    TORCH_CHECK(d % 2 == 0, "the sinusoidal encoding needs an even width, got ", d);
    // The release: position * exp(arange(0, d, 2) * (-ln 10000 / d)); sin on even, cos on odd.
    const auto div_term =
        torch::exp(torch::arange(0, d, 2, torch::kFloat32) * (-std::log(10000.0) / static_cast<double>(d)));
    const auto angle = positions.unsqueeze(-1) * div_term;  // [..., T, d / 2]
    return torch::stack({torch::sin(angle), torch::cos(angle)}, -1).flatten(-2);
}

void copy_bundle_tensor(const SafeTensors& weights, const std::string& name, torch::Tensor& target) {
    const TensorInfo& info = weights.at(name);
    TORCH_CHECK(target.is_contiguous() && target.scalar_type() == torch::kFloat32, "parameter ", name);
    if (info.dtype == DType::kF32) {
        std::memcpy(target.data_ptr<float>(), weights.data(info), info.nbytes());
    } else {
        const std::vector<float> values = weights.to_float32(info);
        std::memcpy(target.data_ptr<float>(), values.data(), values.size() * sizeof(float));
    }
}

torch::Tensor lengths_to_valid(const torch::Tensor& lengths, int64_t max_len) {
    auto range = torch::arange(max_len, lengths.options().dtype(torch::kInt64));
    return range.unsqueeze(0) < lengths.to(torch::kInt64).unsqueeze(1);
}

torch::Tensor linear_weights(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b) {
    if (w.scalar_type() != x.scalar_type())  // bf16 weights: compute in bf16 (oneDNN), return float32
        return torch::linear(x.to(w.scalar_type()), w, b).to(x.scalar_type());
    // (oneDNN's fp32 matmul through at::mkldnn_linear was tried: faster from Python, but 2-3x
    // SLOWER than BLAS when called from here, measured; so fp32 stays on torch::linear.)
    return torch::linear(x, w, b);
}

torch::Tensor linear_any(const torch::Tensor& x, const torch::nn::Linear& lin) {
    return linear_weights(x, lin->weight, lin->bias);
}

namespace {

torch::nn::Linear make_linear(int64_t in, int64_t out) { return torch::nn::Linear(torch::nn::LinearOptions(in, out)); }

torch::nn::LayerNorm make_norm(int64_t d, double eps) {
    return torch::nn::LayerNorm(torch::nn::LayerNormOptions({d}).eps(eps));
}

void to_bf16(torch::nn::Linear& lin, bool on) {
    torch::NoGradGuard no_grad;
    const auto dtype = on ? torch::kBFloat16 : torch::kFloat32;
    lin->weight.set_data(lin->weight.to(dtype));
    if (lin->bias.defined()) lin->bias.set_data(lin->bias.to(dtype));
}

torch::Tensor activate(const torch::Tensor& x, bool gelu) { return gelu ? torch::gelu(x) : torch::relu(x); }

// Dropout's kept-and-rescaled mask: 1 / (1 - p) with probability 1 - p, else 0 (p < 1: the bundle
// caps dropout at 0.999). torch's CPU dropout draws this mask with bernoulli_(1 - p), a double and
// two generator calls per element; torch::rand draws one float: measured 2.7 ms instead of 6.2 ms for
// a [1920, 512] tensor, and dropout was about a third of a training step. Same distribution and the
// same x * mask arithmetic (and gradient) as torch's, another random stream.
torch::Tensor dropout_mask(torch::IntArrayRef sizes, const torch::TensorOptions& options, double p) {
    torch::NoGradGuard no_grad;
    return torch::rand(sizes, options).ge_(p).div_(1 - p);
}

torch::Tensor maybe_dropout(const torch::Tensor& x, double p, bool training) {
    return training && p > 0 ? x * dropout_mask(x.sizes(), x.options(), p) : x;
}

// Prepends mu/logvar tokens to x [B, L, D], adds PE, runs the encoder stack, returns outputs 0/1.
LatentDistribution encode_tail(const torch::Tensor& x, const torch::Tensor& valid, const torch::Tensor& mu_token,
                               const torch::Tensor& logvar_token, EncoderStack& stack, const TemosArch& arch,
                               bool training) {
    const int64_t B = x.size(0), L = x.size(1), D = x.size(2);
    auto tokens = torch::stack({mu_token, logvar_token}).unsqueeze(0).expand({B, 2, D});
    auto seq = torch::cat({tokens, x}, 1);
    seq = seq + positional_encoding_table(arch.max_positions, D).slice(0, 0, L + 2).unsqueeze(0);
    seq = maybe_dropout(seq, arch.dropout, training);
    torch::Tensor aug_valid;
    if (valid.defined())
        aug_valid = torch::cat({torch::ones({B, 2}, valid.options().dtype(torch::kBool)), valid.to(torch::kBool)}, 1);
    auto out = stack->forward(seq, aug_valid);
    return {out.select(1, 0), out.select(1, 1)};
}

// One post-norm encoder layer's tensors in LibTorch's layouts ([out, in] weights).
struct LayerTensors {
    torch::Tensor qkv_weight, qkv_bias, out_weight, out_bias, ff1_weight, ff1_bias, ff2_weight, ff2_bias;
    torch::Tensor norm1_weight, norm1_bias, norm2_weight, norm2_bias;
    int64_t heads = 0;
    double eps = 0;
    bool gelu = true;
};

// A packed copy of the layer, or null where its sizes, the CPU or a non-float32 tensor rule it out.
std::shared_ptr<PackedEncoderLayer> pack_layer(const LayerTensors& t) {
    const std::vector<const torch::Tensor*> all = {&t.qkv_weight, &t.qkv_bias,    &t.out_weight,   &t.out_bias,
                                                   &t.ff1_weight, &t.ff1_bias,    &t.ff2_weight,   &t.ff2_bias,
                                                   &t.norm1_weight, &t.norm1_bias, &t.norm2_weight, &t.norm2_bias};
    for (const torch::Tensor* tensor : all)
        if (tensor->scalar_type() != torch::kFloat32) return nullptr;
    EncoderLayerWeights w;
    w.d_model = static_cast<int>(t.out_weight.size(0));
    w.ff_size = static_cast<int>(t.ff1_weight.size(0));
    w.heads = static_cast<int>(t.heads);
    if (!PackedEncoderLayer::usable(w.d_model, w.ff_size, w.heads)) return nullptr;
    w.layer_norm_eps = static_cast<float>(t.eps);
    w.gelu = t.gelu;
    std::vector<torch::Tensor> contiguous;  // alive until the constructor has copied them
    const auto data = [&](const torch::Tensor& x) {
        contiguous.push_back(x.detach().contiguous());
        return contiguous.back().data_ptr<float>();
    };
    w.qkv_weight = data(t.qkv_weight);
    w.qkv_bias = data(t.qkv_bias);
    w.out_weight = data(t.out_weight);
    w.out_bias = data(t.out_bias);
    w.ff1_weight = data(t.ff1_weight);
    w.ff1_bias = data(t.ff1_bias);
    w.ff2_weight = data(t.ff2_weight);
    w.ff2_bias = data(t.ff2_bias);
    w.norm1_weight = data(t.norm1_weight);
    w.norm1_bias = data(t.norm1_bias);
    w.norm2_weight = data(t.norm2_weight);
    w.norm2_bias = data(t.norm2_bias);
    return std::make_shared<PackedEncoderLayer>(w);
}

// Packed copies of all the layers, or none when one of them cannot be packed.
std::vector<std::shared_ptr<PackedEncoderLayer>> pack_layers(const std::vector<LayerTensors>& layers) {
    std::vector<std::shared_ptr<PackedEncoderLayer>> packed;
    for (const LayerTensors& layer : layers) {
        packed.push_back(pack_layer(layer));
        if (!packed.back()) return {};
    }
    return packed;
}

// Whether x [B, S, D] with `valid` is a case for the packed layers: one unpadded sequence of
// 1..kMaxRows rows of their width, float32, eval mode, no gradients.
bool packed_applies(const std::vector<std::shared_ptr<PackedEncoderLayer>>& packed, const torch::Tensor& x,
                    const torch::Tensor& valid, bool training) {
    return !packed.empty() && !training && !torch::GradMode::is_enabled() && x.dim() == 3 && x.size(0) == 1 &&
           x.size(1) >= 1 && x.size(1) <= PackedEncoderLayer::kMaxRows && x.size(2) == packed.front()->d_model() &&
           x.scalar_type() == torch::kFloat32 && (!valid.defined() || valid.all().item<bool>());
}

torch::Tensor run_packed(const std::vector<std::shared_ptr<PackedEncoderLayer>>& layers, const torch::Tensor& x) {
    // On LibTorch's threads (at::set_num_threads), as the products it replaces were.
    static const ParallelFor torch_threads = [](int n, const std::function<void(int, int)>& body) {
        at::parallel_for(0, n, 1, [&](int64_t begin, int64_t end) { body(static_cast<int>(begin), static_cast<int>(end)); });
    };
    torch::Tensor y = x.contiguous().clone();
    for (const auto& layer : layers) layer->apply(y.data_ptr<float>(), static_cast<int>(y.size(1)), torch_threads);
    return y;
}

}  // namespace

// ---- attention -------------------------------------------------------------------------------

MultiheadAttentionImpl::MultiheadAttentionImpl(int64_t d, int64_t h, double p)
    : d_model(d), heads(h), dropout(p) {
    TORCH_CHECK(d % h == 0, "d_model must be divisible by heads");
    in_proj_weight = register_parameter("in_proj_weight", torch::empty({3 * d, d}));
    in_proj_bias = register_parameter("in_proj_bias", torch::zeros({3 * d}));
    out_proj = register_module("out_proj", make_linear(d, d));
    // torch.nn.MultiheadAttention's initialisation: xavier_uniform in_proj, zero biases.
    torch::NoGradGuard no_grad;
    torch::nn::init::xavier_uniform_(in_proj_weight);
    out_proj->bias.zero_();
}

torch::Tensor MultiheadAttentionImpl::forward(const torch::Tensor& x, const torch::Tensor& valid) {
    const int64_t B = x.size(0), S = x.size(1), hd = d_model / heads;
    auto qkv = linear_weights(x, in_proj_weight, in_proj_bias);
    auto parts = qkv.view({B, S, 3, heads, hd}).permute({2, 0, 3, 1, 4});  // [3, B, H, S, hd]
    auto q = parts[0] * (1.0 / std::sqrt(static_cast<double>(hd)));
    auto scores = torch::matmul(q, parts[1].transpose(-2, -1));  // [B, H, S, S]
    if (valid.defined())
        scores = scores.masked_fill(valid.logical_not().view({B, 1, 1, S}), -std::numeric_limits<float>::infinity());
    auto attn = torch::softmax(scores, -1);
    attn = maybe_dropout(attn, dropout, is_training());
    auto ctx = torch::matmul(attn, parts[2]).transpose(1, 2).reshape({B, S, d_model});
    return linear_any(ctx, out_proj);
}

torch::Tensor MultiheadAttentionImpl::single_memory(const torch::Tensor& z, int64_t frames) {
    const int64_t B = z.size(0), hd = d_model / heads;
    auto w_v = in_proj_weight.slice(0, 2 * d_model, 3 * d_model);
    auto b_v = in_proj_bias.slice(0, 2 * d_model, 3 * d_model);
    auto v = linear_weights(z, w_v, b_v);
    if (!is_training() || dropout <= 0) return linear_any(v, out_proj);  // [B, D]
    // The one attention weight (1.0) of each (sample, head, frame) goes through dropout.
    auto weight = dropout_mask({B, frames, heads, 1}, z.options(), dropout);
    auto ctx = (weight * v.view({B, 1, heads, hd})).reshape({B, frames, d_model});
    return linear_any(ctx, out_proj);
}

// ---- layers ---------------------------------------------------------------------------------

EncoderLayerImpl::EncoderLayerImpl(const TemosArch& a) : dropout(a.dropout), gelu(a.activation != "relu") {
    self_attn = register_module("self_attn", MultiheadAttention(a.latent_dim, a.num_heads, a.dropout));
    linear1 = register_module("linear1", make_linear(a.latent_dim, a.ff_size));
    linear2 = register_module("linear2", make_linear(a.ff_size, a.latent_dim));
    norm1 = register_module("norm1", make_norm(a.latent_dim, a.layer_norm_eps));
    norm2 = register_module("norm2", make_norm(a.latent_dim, a.layer_norm_eps));
}

torch::Tensor EncoderLayerImpl::forward(torch::Tensor x, const torch::Tensor& valid) {
    const bool tr = is_training();
    x = norm1(x + maybe_dropout(self_attn->forward(x, valid), dropout, tr));
    auto ff = linear_any(maybe_dropout(activate(linear_any(x, linear1), gelu), dropout, tr), linear2);
    return norm2(x + maybe_dropout(ff, dropout, tr));
}

DecoderLayerImpl::DecoderLayerImpl(const TemosArch& a) : dropout(a.dropout), gelu(a.activation != "relu") {
    self_attn = register_module("self_attn", MultiheadAttention(a.latent_dim, a.num_heads, a.dropout));
    multihead_attn = register_module("multihead_attn", MultiheadAttention(a.latent_dim, a.num_heads, a.dropout));
    linear1 = register_module("linear1", make_linear(a.latent_dim, a.ff_size));
    linear2 = register_module("linear2", make_linear(a.ff_size, a.latent_dim));
    norm1 = register_module("norm1", make_norm(a.latent_dim, a.layer_norm_eps));
    norm2 = register_module("norm2", make_norm(a.latent_dim, a.layer_norm_eps));
    norm3 = register_module("norm3", make_norm(a.latent_dim, a.layer_norm_eps));
}

torch::Tensor DecoderLayerImpl::forward(torch::Tensor x, const torch::Tensor& z, const torch::Tensor& valid) {
    x = norm1(x + maybe_dropout(self_attn->forward(x, valid), dropout, is_training()));
    return after_self_attention(x, z);
}

torch::Tensor DecoderLayerImpl::after_self_attention(torch::Tensor x, const torch::Tensor& z) {
    const bool tr = is_training();
    auto cross = multihead_attn->single_memory(z, x.size(1));
    if (cross.dim() == 2) cross = cross.unsqueeze(1);  // one vector per sample, broadcast over frames
    x = norm2(x + maybe_dropout(cross, dropout, tr));
    auto ff = linear_any(maybe_dropout(activate(linear_any(x, linear1), gelu), dropout, tr), linear2);
    return norm3(x + maybe_dropout(ff, dropout, tr));
}

EncoderStackImpl::EncoderStackImpl(const TemosArch& a) {
    layers = register_module("layers", torch::nn::ModuleList());
    for (int64_t i = 0; i < a.num_layers; ++i) layers->push_back(EncoderLayer(a));
}

torch::Tensor EncoderStackImpl::forward(torch::Tensor x, const torch::Tensor& valid) {
    if (packed_applies(packed_, x, valid, is_training())) return run_packed(packed_, x);
    for (const auto& layer : *layers) x = layer->as<EncoderLayerImpl>()->forward(x, valid);
    return x;
}

void EncoderStackImpl::pack_for_inference() {
    std::vector<LayerTensors> tensors;
    for (const auto& module : *layers) {
        const auto& l = *module->as<EncoderLayerImpl>();
        tensors.push_back({l.self_attn->in_proj_weight, l.self_attn->in_proj_bias, l.self_attn->out_proj->weight,
                           l.self_attn->out_proj->bias, l.linear1->weight, l.linear1->bias, l.linear2->weight,
                           l.linear2->bias, l.norm1->weight, l.norm1->bias, l.norm2->weight, l.norm2->bias,
                           l.self_attn->heads, l.norm1->options.eps(), l.gelu});
    }
    packed_ = pack_layers(tensors);
}

DecoderStackImpl::DecoderStackImpl(const TemosArch& a) {
    layers = register_module("layers", torch::nn::ModuleList());
    for (int64_t i = 0; i < a.num_layers; ++i) layers->push_back(DecoderLayer(a));
}

// ---- DistilBERT -----------------------------------------------------------------------------

DistilBertImpl::DistilBertImpl(const DistilBertConfig& a) : arch_(a) {
    auto embeddings = register_module("embeddings", std::make_shared<torch::nn::Module>());
    word_ = embeddings->register_module("word_embeddings", torch::nn::Embedding(a.vocab_size, a.dim));
    position_ = embeddings->register_module("position_embeddings", torch::nn::Embedding(a.max_positions, a.dim));
    emb_norm_ = embeddings->register_module("LayerNorm", make_norm(a.dim, a.layer_norm_eps));
    auto transformer = register_module("transformer", std::make_shared<torch::nn::Module>());
    auto list = transformer->register_module("layer", torch::nn::ModuleList());
    for (int64_t i = 0; i < a.num_layers; ++i) {
        auto block = std::make_shared<torch::nn::Module>();
        auto attention = block->register_module("attention", std::make_shared<torch::nn::Module>());
        Block b;
        b.q = attention->register_module("q_lin", make_linear(a.dim, a.dim));
        b.k = attention->register_module("k_lin", make_linear(a.dim, a.dim));
        b.v = attention->register_module("v_lin", make_linear(a.dim, a.dim));
        b.out = attention->register_module("out_lin", make_linear(a.dim, a.dim));
        b.sa_norm = block->register_module("sa_layer_norm", make_norm(a.dim, a.layer_norm_eps));
        auto ffn = block->register_module("ffn", std::make_shared<torch::nn::Module>());
        b.lin1 = ffn->register_module("lin1", make_linear(a.dim, a.hidden_dim));
        b.lin2 = ffn->register_module("lin2", make_linear(a.hidden_dim, a.dim));
        b.out_norm = block->register_module("output_layer_norm", make_norm(a.dim, a.layer_norm_eps));
        list->push_back(block);
        blocks_.push_back(b);
    }
    // Frozen, as in the release.
    for (auto& p : parameters()) p.set_requires_grad(false);
}

void DistilBertImpl::set_bf16(bool on) {
    for (auto& b : blocks_)
        for (auto* lin : {&b.q, &b.k, &b.v, &b.out, &b.lin1, &b.lin2}) to_bf16(*lin, on);
    packed_.clear();
    bf16_ = on;
}

void DistilBertImpl::pack_for_inference() {
    torch::NoGradGuard no_grad;
    std::vector<LayerTensors> tensors;
    for (const auto& b : blocks_)
        tensors.push_back({torch::cat({b.q->weight, b.k->weight, b.v->weight}), torch::cat({b.q->bias, b.k->bias, b.v->bias}),
                           b.out->weight, b.out->bias, b.lin1->weight, b.lin1->bias, b.lin2->weight, b.lin2->bias,
                           b.sa_norm->weight, b.sa_norm->bias, b.out_norm->weight, b.out_norm->bias, arch_.num_heads,
                           arch_.layer_norm_eps, true});
    packed_ = pack_layers(tensors);  // none with bf16 weights
}

torch::Tensor DistilBertImpl::forward(const torch::Tensor& ids, const torch::Tensor& valid) {
    // Frozen backbone: no dropout, no gradients, whatever the parent's mode.
    torch::NoGradGuard no_grad;
    const int64_t B = ids.size(0), L = ids.size(1), H = arch_.num_heads, hd = arch_.dim / arch_.num_heads;
    TORCH_CHECK(L <= arch_.max_positions, "DistilBERT accepts at most ", arch_.max_positions, " tokens");
    auto positions = torch::arange(L, ids.options().dtype(torch::kInt64));
    auto x = emb_norm_(word_(ids) + position_(positions).unsqueeze(0));
    if (packed_applies(packed_, x, valid, false)) return run_packed(packed_, x);
    torch::Tensor key_mask;
    if (valid.defined()) key_mask = valid.logical_not().view({B, 1, 1, L});
    const double scale = 1.0 / std::sqrt(static_cast<double>(hd));
    for (auto& b : blocks_) {
        auto heads_of = [&](const torch::Tensor& t) { return t.view({B, L, H, hd}).transpose(1, 2); };
        auto q = heads_of(linear_any(x, b.q) * scale);
        auto k = heads_of(linear_any(x, b.k));
        auto v = heads_of(linear_any(x, b.v));
        auto scores = torch::matmul(q, k.transpose(-2, -1));
        // HF fills with the dtype's lowest value; it equals -inf after softmax unless a whole row
        // is masked, which [CLS] prevents.
        if (key_mask.defined()) scores = scores.masked_fill(key_mask, std::numeric_limits<float>::lowest());
        auto ctx = torch::matmul(torch::softmax(scores, -1), v).transpose(1, 2).reshape({B, L, arch_.dim});
        x = b.sa_norm(linear_any(ctx, b.out) + x);
        auto ff = linear_any(torch::gelu(linear_any(x, b.lin1)), b.lin2);
        x = b.out_norm(ff + x);
    }
    return x;
}

namespace {
std::mutex& kinds_mutex() {
    static std::mutex m;
    return m;
}

// The DistilBERT kind's tokenizer: WordPiece on the bundle's vocabulary; unknown words are the
// basic words whose WordPiece is [UNK].
std::function<TextTokens(const std::string&)> make_wordpiece_tokenizer(const ModelBundle& bundle) {
    auto tok = std::make_shared<WordPieceTokenizer>(WordPieceTokenizer::from_vocab_file(bundle.file_for_role("vocab")));
    const int64_t expected = bundle.config.text_encoder.distilbert.vocab_size;
    if (static_cast<int64_t>(tok->vocab_size()) != expected)
        throw InputError(bundle.file_for_role("vocab") + ": " + std::to_string(tok->vocab_size()) +
                         " tokens, but config.json field 'text_encoder.distilbert.vocab_size' is " + std::to_string(expected));
    return [tok](const std::string& text) {
        TextTokens out;
        out.ids = tok->encode(text);  // InputError: invalid UTF-8, no token, > 512 positions
        out.tokens.reserve(out.ids.size());
        for (int id : out.ids) out.tokens.push_back(tok->id_to_token(id));
        for (const auto& word : tok->basic_words(text)) {
            auto pieces = tok->wordpiece(word);
            if (pieces.size() == 1 && pieces[0] == "[UNK]") out.unknown_words.push_back(word);
        }
        return out;
    };
}

std::map<std::string, TextEncoderKindHooks>& kinds() {
    static std::map<std::string, TextEncoderKindHooks> k{
        {"distilbert", TextEncoderKindHooks{[](const TemosArch& a) -> std::shared_ptr<TextBackboneImpl> {
                                                return std::make_shared<DistilBertImpl>(a.bert);
                                            },
                                            make_wordpiece_tokenizer, nullptr}}};  // no files beyond the weights
    return k;
}
}  // namespace

void register_text_encoder_kind(const std::string& kind, TextEncoderKindHooks hooks) {
    std::lock_guard<std::mutex> lock(kinds_mutex());
    kinds()[kind] = std::move(hooks);
}

TextEncoderKindHooks text_encoder_kind(const std::string& kind) {
    std::lock_guard<std::mutex> lock(kinds_mutex());
    auto it = kinds().find(kind);
    if (it != kinds().end()) return it->second;
    std::string known;
    for (const auto& entry : kinds()) known += (known.empty() ? "" : ", ") + entry.first;
    throw InputError("text encoder kind '" + kind + "' is not available in this build (known: " + known + ")");
}

std::shared_ptr<TextBackboneImpl> make_text_backbone(const TemosArch& arch) {
    auto backbone = text_encoder_kind(arch.text_kind).make_backbone(arch);
    if (backbone->width() != arch.text_width)
        throw InputError("text encoder kind '" + arch.text_kind + "' has width " + std::to_string(backbone->width()) +
                         " but the architecture says text_width " + std::to_string(arch.text_width));
    return backbone;
}

// ---- TEMOS encoders and decoder ---------------------------------------------------------------

TextEncoderImpl::TextEncoderImpl(const TemosArch& a) : arch(a) {
    text_model = register_module("text_model", make_text_backbone(a));
    projection_linear = make_linear(a.text_width, a.latent_dim);
    projection = register_module("projection", torch::nn::Sequential(torch::nn::ReLU(), projection_linear));
    mu_token = register_parameter("mu_token", torch::randn({a.latent_dim}));
    logvar_token = register_parameter("logvar_token", torch::randn({a.latent_dim}));
    seqTransEncoder = register_module("seqTransEncoder", EncoderStack(a));
}

LatentDistribution TextEncoderImpl::forward(const torch::Tensor& ids, const torch::Tensor& valid) {
    return head(text_model->forward(ids, valid), valid);
}

LatentDistribution TextEncoderImpl::head(const torch::Tensor& hidden, const torch::Tensor& valid) {
    auto x = linear_any(torch::relu(hidden), projection_linear);
    return encode_tail(x, valid, mu_token, logvar_token, seqTransEncoder, arch, is_training());
}

MotionEncoderImpl::MotionEncoderImpl(const TemosArch& a) : arch(a) {
    skel_embedding = register_module("skel_embedding", make_linear(a.nfeats, a.latent_dim));
    mu_token = register_parameter("mu_token", torch::randn({a.latent_dim}));
    logvar_token = register_parameter("logvar_token", torch::randn({a.latent_dim}));
    seqTransEncoder = register_module("seqTransEncoder", EncoderStack(a));
}

LatentDistribution MotionEncoderImpl::forward(const torch::Tensor& features, const torch::Tensor& valid) {
    return encode_tail(linear_any(features, skel_embedding), valid, mu_token, logvar_token, seqTransEncoder, arch,
                       is_training());
}

MotionDecoderImpl::MotionDecoderImpl(const TemosArch& a) : arch(a) {
    seqTransDecoder = register_module("seqTransDecoder", DecoderStack(a));
    final_layer = register_module("final_layer", make_linear(a.latent_dim, a.nfeats));
    // Last, so that the other layers draw the same random weights for a seed with or without it.
    if (a.decoder_query_film) {
        query_film = register_module("query_film", make_linear(a.latent_dim, 2 * a.latent_dim));
        torch::NoGradGuard no_grad;  // zero: the decoder starts as the release's
        query_film->weight.zero_();
        query_film->bias.zero_();
    }
    if (a.decoder_query_tempo) {
        TORCH_CHECK(a.decoder_query_film, "the decoder's tempo comes with its latent modulation");
        query_tempo = register_module("query_tempo", make_linear(a.latent_dim, 1));
        torch::NoGradGuard no_grad;  // zero: tempo 1, the film decoder
        query_tempo->weight.zero_();
        query_tempo->bias.zero_();
    }
}

torch::Tensor MotionDecoderImpl::forward(const torch::Tensor& z, const torch::Tensor& valid,
                                         const torch::Tensor& positions) {
    const int64_t B = z.size(0), T = valid.size(1), D = arch.latent_dim;
    TORCH_CHECK(T <= arch.max_positions, "at most ", arch.max_positions, " frames");
    TORCH_CHECK(!positions.defined() || positions.sizes() == valid.sizes(), "query positions must be [B, T]");
    auto x = time_queries(z, T, positions);
    if (x.size(0) != B) x = x.expand({B, T, D});
    x = maybe_dropout(x, arch.dropout, is_training());
    for (size_t i = 0; i < seqTransDecoder->layers->size(); ++i) x = seqTransDecoder->layer(i).forward(x, z, valid);
    auto out = linear_any(x, final_layer);
    return out.masked_fill(valid.logical_not().unsqueeze(-1), 0.0);
}

torch::Tensor MotionDecoderImpl::time_queries(const torch::Tensor& z, int64_t T, const torch::Tensor& positions) {
    const int64_t D = arch.latent_dim;
    TORCH_CHECK(!positions.defined() || query_tempo, "query positions need the decoder's tempo");
    auto pe = positions.defined() ? sinusoidal_encoding(positions, D)  // [B, T, D]
              : query_tempo      ? sinusoidal_encoding(tempo_positions(z, T), D)
                                 : positional_encoding_table(arch.max_positions, D).slice(0, 0, T).unsqueeze(0);
    if (!query_film) return pe;
    auto film = query_film(z).unsqueeze(1);  // [B, 1, 2D]
    return pe * (1.0 + film.slice(2, 0, D)) + film.slice(2, D, 2 * D);
}

torch::Tensor MotionDecoderImpl::log_tempo(const torch::Tensor& z) {
    return std::log(arch.decoder_tempo_range) * torch::tanh(query_tempo(z));
}

torch::Tensor MotionDecoderImpl::tempo_positions(const torch::Tensor& z, int64_t T) {
    return torch::arange(T, torch::kFloat32) * torch::exp(log_tempo(z));
}

torch::Tensor MotionDecoderImpl::decode_same_length(const torch::Tensor& z, int64_t T) {
    const int64_t B = z.size(0), D = arch.latent_dim;
    TORCH_CHECK(T >= 1 && T <= arch.max_positions, "frames must be in 1..", arch.max_positions);
    auto& first = seqTransDecoder->layer(0);
    // Modulated queries differ per sample; the release's are shared, and so is layer 0's
    // self-attention block.
    auto x = query_film ? first.forward(time_queries(z, T), z)
                        : first.after_self_attention(shared_first_block(T).expand({B, T, D}), z);
    for (size_t i = 1; i < seqTransDecoder->layers->size(); ++i) x = seqTransDecoder->layer(i).forward(x, z);
    return linear_any(x, final_layer);
}

torch::Tensor MotionDecoderImpl::shared_first_block(int64_t T) {
    if (auto kept = first_block_.find(T); kept != first_block_.end()) return kept->second;
    auto& first = seqTransDecoder->layer(0);
    auto pe = time_queries({}, T);  // [1, T, D]: the encoding alone
    auto shared = first.norm1(pe + first.self_attn->forward(pe));
    if (keep_first_block_) {
        int64_t kept_rows = 0;  // the keys are the lengths
        for (const auto& entry : first_block_) kept_rows += entry.first;
        if (kept_rows + T > kFirstBlockRows) first_block_.clear();  // a window's slider visits many lengths
        first_block_.emplace(T, shared);
    }
    return shared;
}

void MotionDecoderImpl::keep_first_block_per_length() {
    keep_first_block_ = true;
    first_block_.clear();
}

void MotionDecoderImpl::set_bf16(bool on) {
    first_block_.clear();
    for (size_t i = 0; i < seqTransDecoder->layers->size(); ++i) {
        auto& l = seqTransDecoder->layer(i);
        to_bf16(l.linear1, on);
        to_bf16(l.linear2, on);
        to_bf16(l.self_attn->out_proj, on);
        to_bf16(l.multihead_attn->out_proj, on);
        torch::NoGradGuard no_grad;
        const auto dtype = on ? torch::kBFloat16 : torch::kFloat32;
        for (auto* t : {&l.self_attn->in_proj_weight, &l.self_attn->in_proj_bias, &l.multihead_attn->in_proj_weight,
                        &l.multihead_attn->in_proj_bias})
            t->set_data(t->to(dtype));
    }
    bf16 = on;
}

TemosNetImpl::TemosNetImpl(const TemosArch& a) : arch(a) {
    textencoder = register_module("textencoder", TextEncoder(a));
    motionencoder = register_module("motionencoder", MotionEncoder(a));
    motiondecoder = register_module("motiondecoder", MotionDecoder(a));
}

void TemosNetImpl::pack_for_inference() {
    textencoder->text_model->pack_for_inference();
    textencoder->seqTransEncoder->pack_for_inference();
    motionencoder->seqTransEncoder->pack_for_inference();
    motiondecoder->keep_first_block_per_length();
}

}  // namespace tv::net
