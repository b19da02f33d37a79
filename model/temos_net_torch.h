// temos_net_torch.h: the TEMOS network as LibTorch modules (torch-internal header).
//
// Included only by model/*.cpp and the training code (issue 5); app/ and the other layers use the
// torch-free model/temos.h. Every parameter carries the official checkpoint's name (its
// state_dict key), so `TemosNet::named_parameters()` yields exactly "textencoder.text_model....",
// "motiondecoder.seqTransDecoder.layers.N.multihead_attn.in_proj_weight", ... and a bundle
// loads by name. The layers are written here (not torch::nn::Transformer*) to control the
// activation (exact-erf GELU), post-norm, the key-padding masks and the fast inference paths.
//
// Layout: the release is seq-first ([T, B, D]); these modules take batch-first tensors
// ([B, T, D]). The arithmetic is the same per (batch, position); only the loop order differs.
// Masks are `valid` tensors [B, T] of bool, true for real tokens/frames (the release's `mask`).
//
// Training (issue 5): all modules honour train()/eval(): dropout 0.1 after the positional
// encoding, on attention weights (also the single-memory cross-attention weights), after each
// sub-block and inside the feed-forward, exactly where torch.nn.Transformer*Layer puts it.
// The text backbone is frozen: it always runs without dropout and without gradients.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include <torch/torch.h>

#include "model/bundle.h"
#include "model/packed_encoder_layer.h"
#include "model/temos.h"
#include "model/temos_net.h"

namespace tv::net {

// The [max_positions, d] interleaved sinusoidal table (the release's `pe` buffer without its
// singleton batch axis). Computed once per (rows, d) and cached; thread-safe.
torch::Tensor positional_encoding_table(int64_t rows, int64_t d);
// The same encoding at any (fractional) positions [..., T] -> [..., T, d]: sin(p * w_i) at 2i,
// cos(p * w_i) at 2i + 1, w_i = 10000^(-2i / d). Differentiable in the positions.
torch::Tensor sinusoidal_encoding(const torch::Tensor& positions, int64_t d);

// nn.MultiheadAttention's parameters (in_proj_weight [3D, D] = q,k,v stacked; in_proj_bias;
// out_proj) with the two uses TEMOS makes of it.
class MultiheadAttentionImpl : public torch::nn::Module {
public:
    MultiheadAttentionImpl(int64_t d_model, int64_t heads, double dropout);
    // Self-attention over x [B, S, D]; `valid` [B, S] bool (undefined: all valid).
    torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& valid = {});
    // Cross-attention from `frames` queries to ONE memory token z [B, D]. Softmax over a single
    // key is 1, so the result is out_proj(W_v z + b_v), the same for every frame: returns [B, D]
    // in eval mode. In train mode the attention weight of each (sample, head, frame) is dropped
    // out like torch does, so it returns [B, frames, D].
    torch::Tensor single_memory(const torch::Tensor& z, int64_t frames);

    torch::Tensor in_proj_weight, in_proj_bias;
    torch::nn::Linear out_proj{nullptr};
    int64_t d_model, heads;
    double dropout;
};
TORCH_MODULE(MultiheadAttention);

// nn.TransformerEncoderLayer(d, heads, ff, dropout, activation="gelu", norm_first=False).
class EncoderLayerImpl : public torch::nn::Module {
public:
    explicit EncoderLayerImpl(const TemosArch& arch);
    torch::Tensor forward(torch::Tensor x, const torch::Tensor& valid = {});

    MultiheadAttention self_attn{nullptr};
    torch::nn::Linear linear1{nullptr}, linear2{nullptr};
    torch::nn::LayerNorm norm1{nullptr}, norm2{nullptr};
    double dropout;
    bool gelu;
};
TORCH_MODULE(EncoderLayer);

// nn.TransformerDecoderLayer with the same options; memory is always ONE token (the latent z).
class DecoderLayerImpl : public torch::nn::Module {
public:
    explicit DecoderLayerImpl(const TemosArch& arch);
    // x [B, T, D] queries, z [B, D] memory, valid [B, T].
    torch::Tensor forward(torch::Tensor x, const torch::Tensor& z, const torch::Tensor& valid = {});
    // Second half of the layer (after self-attention): norm2(x + cross(z)) then the feed-forward.
    torch::Tensor after_self_attention(torch::Tensor x, const torch::Tensor& z);

    MultiheadAttention self_attn{nullptr}, multihead_attn{nullptr};
    torch::nn::Linear linear1{nullptr}, linear2{nullptr};
    torch::nn::LayerNorm norm1{nullptr}, norm2{nullptr}, norm3{nullptr};
    double dropout;
    bool gelu;
};
TORCH_MODULE(DecoderLayer);

// nn.TransformerEncoder without a final norm: the module holding `layers.N`.
class EncoderStackImpl : public torch::nn::Module {
public:
    explicit EncoderStackImpl(const TemosArch& arch);
    torch::Tensor forward(torch::Tensor x, const torch::Tensor& valid = {});
    // Packs the layers for few-row inference (model/packed_encoder_layer.h): from then on,
    // forward() of one unpadded sequence of at most PackedEncoderLayer::kMaxRows rows in eval mode
    // without gradients runs on the packed copy. Call it again after changing the weights.
    void pack_for_inference();
    bool packed() const { return !packed_.empty(); }
    torch::nn::ModuleList layers{nullptr};

private:
    std::vector<std::shared_ptr<PackedEncoderLayer>> packed_;
};
TORCH_MODULE(EncoderStack);

// nn.TransformerDecoder without a final norm.
class DecoderStackImpl : public torch::nn::Module {
public:
    explicit DecoderStackImpl(const TemosArch& arch);
    torch::nn::ModuleList layers{nullptr};
    DecoderLayerImpl& layer(size_t i) { return *layers[i]->as<DecoderLayerImpl>(); }
};
TORCH_MODULE(DecoderStack);

// A text backbone: token ids -> one vector per token. The pluggable part of the text encoder:
// "distilbert" is built in; another kind (e.g. "glove" of the training issue) derives from this
// and is registered with register_text_backbone_kind(). The backbone is frozen.
class TextBackboneImpl : public torch::nn::Module {
public:
    // ids [B, L] int64, valid [B, L] bool (undefined: all valid) -> [B, L, width()] float32.
    virtual torch::Tensor forward(const torch::Tensor& ids, const torch::Tensor& valid) = 0;
    virtual int64_t width() const = 0;
    // Store the big matrices as bfloat16 (inference speed); a no-op for kinds that gain nothing.
    virtual void set_bf16(bool) {}
    // As EncoderStackImpl::pack_for_inference; a no-op for kinds that gain nothing.
    virtual void pack_for_inference() {}
};

// DistilBERT base: embeddings + 6 post-norm blocks; names as in the checkpoint under text_model.
class DistilBertImpl : public TextBackboneImpl {
public:
    explicit DistilBertImpl(const DistilBertConfig& arch);
    torch::Tensor forward(const torch::Tensor& ids, const torch::Tensor& valid) override;
    int64_t width() const override { return arch_.dim; }
    void set_bf16(bool on) override;
    bool bf16() const { return bf16_; }
    // Packs the fp32 blocks for one prompt of at most PackedEncoderLayer::kMaxRows tokens (none
    // with bf16 weights; set_bf16 drops the packed copy, call this again after it).
    void pack_for_inference() override;
    bool packed() const { return !packed_.empty(); }

private:
    struct Block {
        torch::nn::Linear q{nullptr}, k{nullptr}, v{nullptr}, out{nullptr}, lin1{nullptr}, lin2{nullptr};
        torch::nn::LayerNorm sa_norm{nullptr}, out_norm{nullptr};
    };
    DistilBertConfig arch_;
    torch::nn::Embedding word_{nullptr}, position_{nullptr};
    torch::nn::LayerNorm emb_norm_{nullptr};
    std::vector<Block> blocks_;
    std::vector<std::shared_ptr<PackedEncoderLayer>> packed_;  // one per block, or none
    bool bf16_ = false;
};

// A text-encoder kind: how to build its backbone and its tokenizer. "distilbert" is built in
// (WordPiece on the bundle's "vocab" file); another kind (e.g. "glove") registers its hooks with
// register_text_encoder_kind() before a bundle of that kind is loaded or trained. The backbone's
// parameters are loaded by name from weights.safetensors under "textencoder.text_model."; its
// tensor list for the bundle check is taken from the constructed module.
struct TextEncoderKindHooks {
    std::function<std::shared_ptr<TextBackboneImpl>(const TemosArch&)> make_backbone;
    // Reads the kind's files from the bundle and returns the prompt -> tokens function (it must
    // throw InputError for an empty/invalid prompt and report unknown words in TextTokens).
    std::function<std::function<TextTokens(const std::string&)>(const ModelBundle&)> make_tokenizer;
    // Optional: after the weights are loaded, fill backbone state kept outside weights.safetensors
    // (e.g. the GloVe table of the bundle's own file).
    std::function<void(TextBackboneImpl&, const ModelBundle&)> load_backbone_files;
};
// Registers (or replaces) a kind. Thread-safe.
void register_text_encoder_kind(const std::string& kind, TextEncoderKindHooks hooks);
// The hooks of arch.text_kind; throws tv::InputError naming the kind and the known kinds.
TextEncoderKindHooks text_encoder_kind(const std::string& kind);
// Builds the backbone of arch.text_kind and checks its width against arch.text_width.
std::shared_ptr<TextBackboneImpl> make_text_backbone(const TemosArch& arch);

// The release's ActorAgnostic encoders share this tail: mu/logvar tokens prepended, PE added,
// six encoder layers with the key-padding mask; outputs 0 and 1 are mu and logvar.
struct LatentDistribution {
    torch::Tensor mu;      // [B, D]
    torch::Tensor logvar;  // [B, D]; sigma = exp(logvar / 2)
};

// textencoder: text_model (backbone), projection (ReLU then Linear, hence ".1"), tokens, layers.
class TextEncoderImpl : public torch::nn::Module {
public:
    explicit TextEncoderImpl(const TemosArch& arch);
    // ids [B, L], valid [B, L] (undefined: all valid).
    LatentDistribution forward(const torch::Tensor& ids, const torch::Tensor& valid = {});
    // The head alone on backbone output [B, L, text_width] (lets training cache frozen features).
    LatentDistribution head(const torch::Tensor& hidden, const torch::Tensor& valid = {});

    std::shared_ptr<TextBackboneImpl> text_model;
    torch::nn::Sequential projection{nullptr};
    torch::nn::Linear projection_linear{nullptr};  // projection[1]
    torch::Tensor mu_token, logvar_token;
    EncoderStack seqTransEncoder{nullptr};
    TemosArch arch;
};
TORCH_MODULE(TextEncoder);

// motionencoder: skel_embedding (Linear 64 -> 256, no ReLU) on normalised features.
class MotionEncoderImpl : public torch::nn::Module {
public:
    explicit MotionEncoderImpl(const TemosArch& arch);
    // features [B, T, 64] normalised, valid [B, T].
    LatentDistribution forward(const torch::Tensor& features, const torch::Tensor& valid = {});

    torch::nn::Linear skel_embedding{nullptr};
    torch::Tensor mu_token, logvar_token;
    EncoderStack seqTransEncoder{nullptr};
    TemosArch arch;
};
TORCH_MODULE(MotionEncoder);

// motiondecoder: zeros + PE queries (optionally modulated by z, TemosArch::decoder_query_film, and
// run at a tempo set by z, decoder_query_tempo), one memory token z, six decoder layers, final_layer.
class MotionDecoderImpl : public torch::nn::Module {
public:
    explicit MotionDecoderImpl(const TemosArch& arch);
    // z [B, D], valid [B, T] (frame t of sample b is real) -> normalised features [B, T, 64],
    // padded frames 0. Differentiable; honours train()/eval(). `positions` [B, T], when given
    // (with arch.decoder_query_tempo only), are the time encoding's positions instead of t * r(z):
    // training with a clip's own cycle-warped time (TrainOptions::phase_warp).
    torch::Tensor forward(const torch::Tensor& z, const torch::Tensor& valid, const torch::Tensor& positions = {});
    // Inference for B latents that share one length T (no padding), under InferenceMode: with the
    // release's queries the first layer's self-attention sees only the positional encoding,
    // identical for every sample, so it runs once and is broadcast (modulated queries differ per
    // sample and take the general path); cross-attention is one vector per layer and sample. May
    // fill the cache below: not for concurrent calls (tv::Temos serialises its calls).
    torch::Tensor decode_same_length(const torch::Tensor& z, int64_t frames);
    // Store the layers' projection and feed-forward weights as bfloat16 (inference speed; the
    // norms and final_layer stay float32).
    void set_bf16(bool on);
    // Promises that the weights no longer change: decode_same_length then keeps the first layer's
    // shared self-attention block per length instead of recomputing it. Call it again after
    // changing the weights (it forgets what it kept; set_bf16 does too).
    void keep_first_block_per_length();

    DecoderStack seqTransDecoder{nullptr};
    torch::nn::Linear final_layer{nullptr};
    torch::nn::Linear query_film{nullptr};   // only with arch.decoder_query_film
    torch::nn::Linear query_tempo{nullptr};  // only with arch.decoder_query_tempo
    TemosArch arch;
    bool bf16 = false;

    // [1 or B, T, D]: the sinusoidal encoding (at `positions`, else at t * tempo with
    // arch.decoder_query_tempo), modulated by z with arch.decoder_query_film.
    torch::Tensor time_queries(const torch::Tensor& z, int64_t frames, const torch::Tensor& positions = {});
    // [B, 1]: log of the tempo r(z) of arch.decoder_query_tempo (see model/temos_net.h).
    torch::Tensor log_tempo(const torch::Tensor& z);
    // [B, T]: the positions t * r(z) the time encoding is taken at (arch.decoder_query_tempo).
    torch::Tensor tempo_positions(const torch::Tensor& z, int64_t frames);

private:
    // [1, T, D]: norm1(PE + self_attn(PE)) of layer 0 for the release's queries, kept per length
    // once keep_first_block_per_length() was called.
    torch::Tensor shared_first_block(int64_t frames);

    static constexpr int64_t kFirstBlockRows = 4096;  // kept frames in all; 4 MB at latent 256
    bool keep_first_block_ = false;
    std::map<int64_t, torch::Tensor> first_block_;  // frames -> [1, T, D]
};
TORCH_MODULE(MotionDecoder);

// The whole TEMOS model; named_parameters() are the checkpoint's state_dict names (without `pe`).
class TemosNetImpl : public torch::nn::Module {
public:
    explicit TemosNetImpl(const TemosArch& arch);
    // Packs the text backbone and both encoders' layers for one-sequence, few-row inference (see
    // EncoderStackImpl::pack_for_inference) and lets the decoder keep its first block (see
    // MotionDecoderImpl::keep_first_block_per_length); the inference model calls it once after
    // loading, and nothing may change the weights after that.
    void pack_for_inference();
    TextEncoder textencoder{nullptr};
    MotionEncoder motionencoder{nullptr};
    MotionDecoder motiondecoder{nullptr};
    TemosArch arch;
};
TORCH_MODULE(TemosNet);

// Copies the bundle tensor `name` (float32, or float16/bf16 widened) into `target`, a contiguous
// float32 parameter or buffer of the same number of elements (checked by the caller).
void copy_bundle_tensor(const SafeTensors& weights, const std::string& name, torch::Tensor& target);

// valid [B, T_max] from lengths (int64 [B]).
torch::Tensor lengths_to_valid(const torch::Tensor& lengths, int64_t max_len);

// A linear layer applied in the weight's dtype (bf16 weights: input cast down, output back to
// float32), so fp32 and bf16 modules share one code path.
torch::Tensor linear_any(const torch::Tensor& x, const torch::nn::Linear& lin);
torch::Tensor linear_weights(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias);

}  // namespace tv::net
