// temos_net.h: the TEMOS network's architecture description and its tensor list (torch-free).
//
// Used by model/temos.cpp (loading a bundle), the bundle check (model/bundle.h: every tensor a
// bundle must hold, with its shape), training (issue 5: architecture sizes are options) and tests
// (parameter counts). The LibTorch modules themselves live in model/temos_net_torch.h, which only
// model/ and training code include. Sizes and names follow the TEMOS release's
// kit-mmm-xyz config and checkpoint (Petrovich et al., ECCV 2022).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "model/bundle.h"

namespace tv {

// The TEMOS VAE around the text backbone. Defaults are the official kit-mmm-xyz model.
struct TemosArch {
    int64_t latent_dim = 256;
    int64_t ff_size = 1024;
    int64_t num_layers = 6;
    // 4, not the 6 the release's config asks for: its key is misspelt and ignored, so 4 were trained.
    int64_t num_heads = 4;
    double dropout = 0.1;
    double layer_norm_eps = 1e-5;
    std::string activation = "gelu";  // feed-forward activation: "gelu" (exact erf) or "relu"
    int64_t nfeats = 64;           // rifke features per frame
    int64_t max_positions = 5000;  // rows of the sinusoidal table `pe`
    // Not in the release (which is false): the decoder's time queries PE(t) become
    // PE(t) * (1 + gamma(z)) + beta(z), [gamma, beta] = motiondecoder.query_film(z), a Linear
    // latent_dim -> 2 latent_dim initialised to zero. Without it z reaches the frames only through
    // cross-attention to one memory token, which adds the same vector to every frame, so the
    // phase of a periodic motion must be built by the nonlinearities; with it the first linear
    // map already sees a z-dependent mix of the sinusoids, i.e. any phase and amplitude per
    // frequency. config.json "decoder_queries": "latent_film" (or "latent_film_tempo", below).
    bool decoder_query_film = false;
    // Not in the release, on top of decoder_query_film: the encoding is taken at positions t * r(z),
    // a tempo r = exp(ln R * tanh(motiondecoder.query_tempo(z))) in 1/R..R (R =
    // decoder_tempo_range, 2 unless config.json says otherwise), that Linear
    // latent_dim -> 1 initialised to zero (r = 1: the film decoder). Scaling and mixing fixed
    // frequencies cannot make a cycle of another frequency hold its phase over a clip: neighbouring
    // channels' frequencies differ by a factor 10000^(2 / latent_dim) (1.155 at 128), so a stride
    // (about 14 frames, 0.45 rad per frame at 12.5 fps) whose cadence falls between two of them
    // drifts a quarter cycle out of phase within a few seconds, and the decoder learns the average
    // of the cadences: limbs that barely move.
    // With r(z) every channel's frequency follows the latent; training teaches r the cycle length
    // of each periodic clip (train/losses.cpp), since through sin(t * r * w) alone it stays at 1.
    // config.json "decoder_queries": "latent_film_tempo".
    bool decoder_query_tempo = false;
    // R above. Training keeps the tempo within exp(+-0.95 ln R) (train/losses.cpp): at R = 2 and
    // latent 128 (a reference cycle of 14.9 frames) cycles of 7.7..29 frames, walks and runs but
    // not a third of the Bandai Namco hand waves (3 to 7 frames per cycle); R = 5 reaches 3.2.
    double decoder_tempo_range = ArchitectureConfig::kDecoderTempoRangeDefault;

    // Text encoder kind: "distilbert" (the official frozen DistilBERT) or another registered kind
    // (e.g. "glove" from the training issue). text_width is the width of the backbone's per-token
    // output that the TEMOS text head projects to latent_dim (768 for DistilBERT, 100 for GloVe).
    std::string text_kind = "distilbert";
    int64_t text_width = 768;
    DistilBertConfig bert;  // the bundle's DistilBERT sizes (model/bundle.h), for the "distilbert" kind
};

// The architecture a bundle's config.json describes (throws InputError for sizes the network
// cannot have, e.g. latent_dim not divisible by num_heads, activation other than gelu).
TemosArch temos_arch_from_config(const BundleConfig& config);

// The decoder's time queries in words, for summaries and training logs: "" for the release's,
// ", decoder queries modulated by the latent" with decoder_query_film, then " at a tempo it sets"
// with decoder_query_tempo and its range when that is not 2, e.g. " (0.2..5x)".
std::string decoder_queries_description(const TemosArch& arch);

// Every tensor of the model in state_dict order, with the checkpoint's names (float32; this is
// the list to give check_tensors() of model/bundle.h). The sinusoidal `pe`
// buffers and DistilBERT's `position_ids` are NOT listed: they are constants we recompute, so a
// converter drops them. With include_text_backbone = false the DistilBERT tensors are left out
// (other kinds list their own backbone tensors).
std::vector<TensorSpec> temos_expected_tensors(const TemosArch& arch, bool include_text_backbone = true);

// Parameter counts, checked against the official checkpoint's (tests/model/decoder_test.cpp;
// computed from the tensor list).
struct TemosParamCounts {
    int64_t encoder_layer = 0;
    int64_t decoder_layer = 0;
    int64_t text_head = 0;        // text encoder without the backbone
    int64_t motion_encoder = 0;
    int64_t motion_decoder = 0;
    int64_t trainable = 0;        // text head + motion encoder + decoder
    int64_t text_backbone = 0;    // DistilBERT: 66,362,880
};
TemosParamCounts temos_param_counts(const TemosArch& arch);

// The interleaved sinusoidal positional encoding value pe[p, c] for width d (the release's `pe`
// buffer).
float temos_positional_encoding(int64_t position, int64_t channel, int64_t d_model);

}  // namespace tv
