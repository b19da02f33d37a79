// temos.h: run a TEMOS model bundle: text -> latent -> motions, motion -> latent, interpolation.
//
// The public, torch-free inference API of the model layer, used by the CLI (app/generate_cli.cpp,
// app/bench_cli.cpp), the GUI's worker thread (issue 6) and the evaluation (issue 5). The network
// itself is model/temos_net_torch.h; this header hides it (pimpl) so that no other layer compiles
// LibTorch headers.
//
// What happens for one prompt (as the TEMOS release samples):
//   text --tokenizer--> ids --text encoder (ONCE)--> (mu, sigma)
//        --z_i = mu + fact * sigma * eps_i--> N latents (eps [N, 256] drawn on the CPU after
//          manual_seed(seed): seed 0's first row is the release's first sample; mean mode: z = mu)
//        --ONE batched decoder pass--> normalised features [N, T, 64] --un-normalise with the
//          bundle's mean/std--> inverse rifke (motion/features.h) --> N motions [T, 21, 3] at 12.5 fps
//          in the TEMOS frame (Y up, MMM units, mirrored world; see motion/motion.h).
// Every sample of one call has the same length T, so callers can stack them ([N, T, 21, 3]).
//
// Threading: a Temos object may be used from any ONE thread at a time (the GUI's worker); calls
// are serialised by an internal mutex anyway. Torch's intra-op thread count is set from
// TemosParams::threads at every call, on the calling thread.
//
// Errors: bad input (empty text, duration <= 0 / NaN / > 5000 frames, N = 0 or > 1000, latent of
// the wrong width, a broken bundle) throws tv::InputError naming the field; anything else is a bug.
//
// Basic usage:
//   auto model = tv::Temos::load("assets/default-model");
//   tv::GenerateOptions opt;  opt.samples = 3;  opt.frames = tv::duration_frames(4.8, false);
//   std::vector<tv::Motion> motions = model->generate("a person walks forward", opt).motions;
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "model/bundle.h"
#include "model/latent_interpolation.h"
#include "motion/motion.h"

namespace tv {

constexpr int kTemosMaxFrames = 5000;   // positional-encoding table length
constexpr int kTemosMaxSamples = 1000;
// Samples x frames decoded in one request: the decoder holds them at once, about 2 KB each (1,000
// samples of 5,000 frames needed 10 GB), so this caps one request near 1 GB.
constexpr long long kTemosMaxSampleFrames = 500000;
// The official model was trained on motions of 10..500 frames (0.8..40 s); longer or shorter
// durations run but leave the training distribution.
constexpr int kTemosTrainedMinFrames = 10;
constexpr int kTemosTrainedMaxFrames = 500;
// Default duration of the CLI and GUI: 5 s (a typical KIT-ML motion; 63 frames).
constexpr double kTemosDefaultSeconds = 5.0;
constexpr int kTemosDefaultFrames = 63;  // duration_frames(kTemosDefaultSeconds, false)

struct TemosParams {
    int threads = 1;                 // torch intra-op threads; 0: leave torch's setting alone
    // Store DistilBERT's linear weights as bfloat16 (AVX-512 BF16): about 2x faster text encoding,
    // features change by ~1e-2 of their std (see the benchmark). Off by default: fp32 is exact.
    bool bf16_text_encoder = false;
    // Same for the decoder's feed-forward weights (the bulk of its FLOPs).
    bool bf16_decoder = false;
    bool check_finite = true;        // scan the weights for NaN/Inf when loading
};
TemosParams temos_default_params();

// Frames for a duration given in seconds (rounded at 12.5 fps) or in 12.5-fps frames (must be an
// integer). Throws InputError naming `what` unless the result is in 1..kTemosMaxFrames and the
// value is finite and > 0.
int duration_frames(double value, bool in_frames, const std::string& what = "duration");

// A diagonal Gaussian in the latent space.
struct LatentGaussian {
    std::vector<float> mu;      // [256]
    std::vector<float> logvar;  // [256]
    std::vector<float> sigma;   // exp(logvar / 2)
};

// What the tokenizer made of a prompt, for the GUI and warnings.
struct TextTokens {
    std::vector<int> ids;                     // including [CLS]/[SEP] for DistilBERT
    std::vector<std::string> tokens;          // pieces as the model sees them
    std::vector<std::string> unknown_words;   // words mapped to [UNK] (or the kind's unknown token)
    bool truncated = false;                   // never for DistilBERT (it refuses > 512 tokens)
};

struct EncodedText {
    std::string text;
    TextTokens tokens;
    LatentGaussian latent;
};

struct SampleOptions {
    int samples = 1;        // 1..1000
    long long seed = 0;     // manual_seed(seed), then eps = randn([samples, 256])
    double fact = 1.0;      // sigma multiplier
    bool mean = false;      // z = mu (generate() then returns ONE motion: all samples would be equal)
};

struct GenerateOptions : SampleOptions {
    int frames = kTemosDefaultFrames;  // 1..5000 (use duration_frames())
};

// One end of an interpolation: a sentence, a motion file, or a motion in memory, each encoded with
// its own encoder (text or motion). The window's endpoint fields and the CLI's --interpolate
// arguments both become one of these.
struct LatentEndpoint {
    std::string text;         // a sentence, or
    std::string motion_file;  // a motion file (BVH, NPY, KIT CSV), loaded at 12.5 fps, or
    Motion motion;            // a motion (used when frames() > 0)
    static LatentEndpoint from_text(std::string t) { LatentEndpoint e; e.text = std::move(t); return e; }
    static LatentEndpoint from_file(std::string path) { LatentEndpoint e; e.motion_file = std::move(path); return e; }
    static LatentEndpoint from_motion(Motion m) { LatentEndpoint e; e.motion = std::move(m); return e; }
    bool is_motion() const { return motion.frames() > 0 || !motion_file.empty(); }
    // How provenance names it: the text, the file name (no folders), or the motion's label.
    std::string name() const;
};

struct InterpolationOptions {
    int steps = 5;           // K >= 2 latents, alpha = k / (K - 1) (interpolate() only)
    bool spherical = false;  // slerp instead of lerp
    // true: interpolate the means (mu_A -> mu_B). false: sample both ends with ONE shared eps
    // (z = mu + fact * sigma * eps) and interpolate those, so a diverse sample moves smoothly.
    bool use_mean = false;
    long long seed = 0;
    double fact = 1.0;
    int frames = kTemosDefaultFrames;
    // Everything but `steps` decides the motion at one alpha (the window's memo key).
    bool operator<(const InterpolationOptions& o) const;
};

// What one prompt gave: its tokens and distribution, one latent per motion, the motions (labels
// "#1".."#N", or "mean"; provenance: text, seed, fact, sample index; seed -1 and fact 0 in mean mode).
struct Generation {
    EncodedText text;
    std::vector<std::vector<float>> latents;
    std::vector<Motion> motions;
};

// Motions between two encoded ends: the alphas, one latent per alpha, the motions (labels
// "alpha 0.25"; provenance: "A -> B" by the ends' names, seed and fact, -1 and 0 with use_mean).
struct Interpolation {
    std::vector<double> alphas;
    std::vector<std::vector<float>> latents;
    std::vector<Motion> motions;
};

// alpha_k = k / (steps - 1), k = 0..steps-1; InputError unless 2 <= steps <= 1000.
std::vector<double> interpolation_alphas(int steps);

class Temos {
public:
    // Loads and checks a bundle directory (config, weights: every name/shape/dtype, finiteness;
    // vocabulary). Throws InputError naming the file and the field or tensor.
    static std::unique_ptr<Temos> load(const std::string& bundle_dir, const TemosParams& params = temos_default_params());
    ~Temos();
    Temos(const Temos&) = delete;
    Temos& operator=(const Temos&) = delete;

    const BundleConfig& config() const;
    const std::string& bundle_dir() const;
    const TemosParams& params() const;
    int latent_dim() const;
    double load_seconds() const;          // wall time of load()
    std::string summary() const;          // one line: kind, sizes, provenance

    // Tokenisation only (cheap; for live display). Throws InputError like encode_text.
    TextTokens tokenize(const std::string& text) const;
    // The text encoder: (mu, logvar, sigma) of one prompt. InputError for an empty text.
    EncodedText encode_text(const std::string& text);
    // Several prompts in ONE padded batch (key-padding masks; what training/eval use).
    std::vector<EncodedText> encode_texts(const std::vector<std::string>& texts);
    // The motion encoder on a motion at 12.5 fps (2..5000 frames): features (heading mode of the
    // bundle), normalised with the bundle's mean/std, encoded.
    LatentGaussian encode_motion(const Motion& motion);
    // Same on already normalised features, frames x 64 (parity tests).
    LatentGaussian encode_features(const std::vector<float>& normalised, int frames);

    // z = mu + fact * sigma * eps (or mu in mean mode), one row per sample.
    std::vector<std::vector<float>> sample_latents(const LatentGaussian& latent, const SampleOptions& options) const;

    // Decoder: ONE batched pass for all latents, all `frames` long. Normalised features, [frames * 64] each.
    std::vector<std::vector<float>> decode_features(const std::vector<std::vector<float>>& latents, int frames);
    // The general (training-path) decoder with per-latent lengths in one padded batch; padded
    // frames are not returned (each result has lengths[i] * 64 values). For tests.
    std::vector<std::vector<float>> decode_features_padded(const std::vector<std::vector<float>>& latents,
                                                           const std::vector<int>& lengths);
    // Latents -> motions (features un-normalised, inverse rifke), 12.5 fps, TEMOS frame.
    std::vector<Motion> decode(const std::vector<std::vector<float>>& latents, int frames);

    // Text -> N motions (text encoded once, one decoder pass). `cancelled` (optional) is asked
    // between encoding and decoding; when it says true, the result has no latents and no motions
    // (the window's worker drops a generation that a newer one superseded).
    Generation generate(const std::string& text, const GenerateOptions& options,
                        const std::function<bool()>& cancelled = {});
    // The text or motion encoder on one interpolation end.
    LatentGaussian encode_endpoint(const LatentEndpoint& end);
    // The latents at `alphas` between two encoded ends (means, or both sampled with one eps).
    std::vector<std::vector<float>> interpolation_latents(const LatentGaussian& a, const LatentGaussian& b,
                                                          const std::vector<double>& alphas,
                                                          const InterpolationOptions& options) const;
    // Those latents decoded in one batch; name_a/name_b are the ends' LatentEndpoint::name().
    Interpolation interpolate_encoded(const LatentGaussian& a, const LatentGaussian& b, const std::string& name_a,
                                      const std::string& name_b, const std::vector<double>& alphas,
                                      const InterpolationOptions& options);
    // K = options.steps motions from A to B (texts or motions in any combination): both ends
    // encoded, then interpolate_encoded at interpolation_alphas(K).
    Interpolation interpolate(const LatentEndpoint& a, const LatentEndpoint& b, const InterpolationOptions& options);

private:
    struct Impl;
    explicit Temos(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace tv
