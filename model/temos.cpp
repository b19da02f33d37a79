// temos.cpp: the inference API of model/temos.h over the LibTorch modules of temos_net_torch.h.
#include "model/temos.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <tuple>
#include <mutex>
#include <sstream>

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include "model/glove_backbone.h"
#include "model/temos_net.h"
#include "model/temos_net_torch.h"
#include "motion/error.h"
#include "motion/features.h"
#include "motion/import.h"

namespace tv {

TemosParams temos_default_params() { return TemosParams{}; }

int duration_frames(double value, bool in_frames, const std::string& what) {
    if (!std::isfinite(value)) throw InputError(what + ": duration must be a finite number");
    if (value <= 0) throw InputError(what + ": duration must be > 0");
    double frames = in_frames ? value : std::round(value * kTemosFps);
    if (in_frames && frames != std::floor(frames))
        throw InputError(what + ": a duration in frames must be a whole number, got " + std::to_string(value));
    if (frames < 1)
        throw InputError(what + ": " + std::to_string(value) + " s is less than one 12.5-fps frame");
    if (frames > kTemosMaxFrames)
        throw InputError(what + ": " + std::to_string(static_cast<long long>(frames)) + " frames is more than the model's " +
                         std::to_string(kTemosMaxFrames) + " (" + std::to_string(static_cast<int>(kTemosMaxFrames / kTemosFps)) +
                         " s at 12.5 fps)");
    return static_cast<int>(frames);
}

std::vector<double> interpolation_alphas(int steps) {
    if (steps < 2 || steps > kTemosMaxSamples)
        throw InputError("--steps: interpolation needs 2.." + std::to_string(kTemosMaxSamples) + " steps, got " +
                         std::to_string(steps));
    std::vector<double> alphas(steps);
    for (int k = 0; k < steps; ++k) alphas[k] = static_cast<double>(k) / (steps - 1);
    return alphas;
}

namespace {

// The duration of a generate / interpolate request (the CLI's --duration).
void check_request_frames(int frames) {
    if (frames < 1 || frames > kTemosMaxFrames)
        throw InputError("--duration: " + std::to_string(frames) + " frames is outside 1.." + std::to_string(kTemosMaxFrames));
}

}  // namespace

struct Temos::Impl {
    ModelBundle bundle;
    TemosArch arch;
    TemosParams params;
    net::TemosNet net{nullptr};
    std::function<TextTokens(const std::string&)> tokenizer;
    FeatureStats stats;
    HeadingMode heading = HeadingMode::kOfficialKneesElbows;
    double load_seconds = 0;
    std::mutex mutex;

    void set_threads() const {
        if (params.threads > 0 && at::get_num_threads() != params.threads) at::set_num_threads(params.threads);
    }

    torch::Tensor latents_tensor(const std::vector<std::vector<float>>& latents) const {
        if (latents.empty()) throw InputError("decode: no latent given");
        if (static_cast<int>(latents.size()) > kTemosMaxSamples)
            throw InputError("decode: at most " + std::to_string(kTemosMaxSamples) + " latents per call, got " +
                             std::to_string(latents.size()));
        auto z = torch::empty({static_cast<int64_t>(latents.size()), arch.latent_dim});
        for (size_t i = 0; i < latents.size(); ++i) {
            if (static_cast<int64_t>(latents[i].size()) != arch.latent_dim)
                throw InputError("decode: latent " + std::to_string(i) + " has " + std::to_string(latents[i].size()) +
                                 " values, the model's latent width is " + std::to_string(arch.latent_dim));
            for (float v : latents[i])
                if (!std::isfinite(v)) throw InputError("decode: latent " + std::to_string(i) + " is not finite");
            std::memcpy(z[static_cast<int64_t>(i)].data_ptr<float>(), latents[i].data(), latents[i].size() * sizeof(float));
        }
        return z;
    }

    // `sigma_scale` multiplies sigma (adds 2 ln of it to logvar); motions are encoded with 1.
    LatentGaussian to_gaussian(const net::LatentDistribution& d, int64_t row, double sigma_scale = 1.0) const {
        auto mu = d.mu[row].contiguous();
        auto logvar = (d.logvar[row] + 2 * std::log(sigma_scale)).contiguous();
        auto sigma = torch::exp(logvar / 2).contiguous();
        LatentGaussian g;
        g.mu.assign(mu.data_ptr<float>(), mu.data_ptr<float>() + mu.numel());
        g.logvar.assign(logvar.data_ptr<float>(), logvar.data_ptr<float>() + logvar.numel());
        g.sigma.assign(sigma.data_ptr<float>(), sigma.data_ptr<float>() + sigma.numel());
        return g;
    }

    // A text encoding's row: its sigma widened by the bundle's text_sigma_scale.
    LatentGaussian text_gaussian(const net::LatentDistribution& d, int64_t row) const {
        return to_gaussian(d, row, bundle.config.sampling.text_sigma_scale);
    }

    std::vector<std::vector<float>> decode_normalised(const std::vector<std::vector<float>>& latents, int frames) {
        if (frames < 1 || frames > std::min<int64_t>(kTemosMaxFrames, arch.max_positions))
            throw InputError("duration: " + std::to_string(frames) + " frames is outside 1.." +
                             std::to_string(std::min<int64_t>(kTemosMaxFrames, arch.max_positions)));
        auto z = latents_tensor(latents);
        c10::InferenceMode guard;
        auto feats = net->motiondecoder->decode_same_length(z, frames).contiguous();
        std::vector<std::vector<float>> out(latents.size());
        const float* p = feats.data_ptr<float>();
        const size_t per = static_cast<size_t>(frames) * arch.nfeats;
        for (size_t i = 0; i < out.size(); ++i) out[i].assign(p + i * per, p + (i + 1) * per);
        return out;
    }

    std::vector<Motion> to_motions(const std::vector<std::vector<float>>& normalised, int frames) const {
        std::vector<Motion> motions;
        motions.reserve(normalised.size());
        for (const auto& f : normalised) {
            Features features;
            features.frames = frames;
            features.values = f;
            unnormalise_features(features, stats);
            motions.push_back(features_to_motion(features, kTemosFps));
        }
        return motions;
    }

    EncodedText encode_one(const std::string& text) {
        EncodedText out;
        out.text = text;
        out.tokens = tokenizer(text);
        auto ids = torch::empty({1, static_cast<int64_t>(out.tokens.ids.size())}, torch::kInt64);
        for (size_t i = 0; i < out.tokens.ids.size(); ++i) ids[0][static_cast<int64_t>(i)] = out.tokens.ids[i];
        c10::InferenceMode guard;
        auto dist = net->textencoder->forward(ids);  // B = 1: no padding, no mask
        out.latent = text_gaussian(dist, 0);
        return out;
    }

    LatentGaussian encode_normalised(const std::vector<float>& normalised, int frames) {
        if (frames < 1 || frames > kTemosMaxFrames)
            throw InputError("motion: " + std::to_string(frames) + " frames is outside 1.." + std::to_string(kTemosMaxFrames));
        if (normalised.size() != static_cast<size_t>(frames) * arch.nfeats)
            throw InputError("motion features: expected " + std::to_string(frames) + " x " + std::to_string(arch.nfeats) +
                             " values, got " + std::to_string(normalised.size()));
        auto x = torch::from_blob(const_cast<float*>(normalised.data()), {1, frames, arch.nfeats}).clone();
        c10::InferenceMode guard;
        return to_gaussian(net->motionencoder->forward(x), 0);
    }

    LatentGaussian encode_motion(const Motion& motion) {
        if (std::abs(motion.fps - kTemosFps) > 1e-3f)
            throw InputError("motion '" + motion.label + "': the model needs 12.5 fps, the motion has " +
                             std::to_string(motion.fps) + " fps (load it with tv::load_motion_file)");
        if (motion.frames() < 2)
            throw InputError("motion '" + motion.label + "': at least 2 frames are needed to encode it");
        Features f = motion_to_features(motion, heading);
        normalise_features(f, stats);
        return encode_normalised(f.values, f.frames);
    }

    LatentGaussian endpoint(const LatentEndpoint& e) {
        if (e.motion.frames() > 0) return encode_motion(e.motion);
        if (!e.motion_file.empty()) return encode_motion(load_motion_file(e.motion_file));
        return encode_one(e.text).latent;
    }
};

Temos::Temos(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Temos::~Temos() = default;

std::unique_ptr<Temos> Temos::load(const std::string& dir, const TemosParams& params) {
    const auto t0 = std::chrono::steady_clock::now();
    if (params.threads < 0) throw InputError("threads: must be >= 0");
    auto impl = std::make_unique<Impl>();
    impl->params = params;
    impl->set_threads();
    SafeTensorsLoadOptions load_options;
    load_options.check_finite = params.check_finite;
    impl->bundle = load_bundle(dir, load_options);
    const BundleConfig& config = impl->bundle.config;
    impl->arch = temos_arch_from_config(config);
    const TemosArch& arch = impl->arch;

    if (config.features.kind != "rifke")
        throw InputError(impl->bundle.file("config.json") + ": field 'features.kind': only \"rifke\" is supported");
    if (static_cast<int64_t>(config.features.mean.size()) != kNumFeatures || arch.nfeats != kNumFeatures)
        throw InputError(impl->bundle.file("config.json") + ": rifke features have 64 dimensions");
    for (int i = 0; i < kNumFeatures; ++i) {
        impl->stats.mean[i] = config.features.mean[i];
        impl->stats.std[i] = config.features.std[i];
    }
    impl->heading = config.features.heading_mode == "hips_shoulders" ? HeadingMode::kHipsShoulders
                                                                     : HeadingMode::kOfficialKneesElbows;

    // The "glove" kind (issue 5, model/glove_backbone.cpp) registers itself here explicitly: a static
    // initialiser in a static library only runs when its object file happens to be linked in.
    net::register_glove_backbone();
    auto hooks = net::text_encoder_kind(arch.text_kind);
    // The text encoder adds two distribution tokens to the words and has positional encodings for
    // max_frames positions: a longer text is refused here instead of failing inside the network.
    const int64_t limit = config.architecture.max_frames - 2;
    impl->tokenizer = [tokenize = hooks.make_tokenizer(impl->bundle), limit](const std::string& text) {
        TextTokens t = tokenize(text);
        if (static_cast<int64_t>(t.ids.size()) > limit)
            throw InputError("text: " + std::to_string(t.ids.size()) + " tokens, more than the " + std::to_string(limit) +
                             " the model's text encoder takes");
        return t;
    };

    torch::NoGradGuard no_grad;
    impl->net = net::TemosNet(arch);
    impl->net->eval();

    // The tensor list: ours (official names), plus the backbone's own for kinds other than DistilBERT.
    std::vector<TensorSpec> specs = temos_expected_tensors(arch, arch.text_kind == "distilbert");
    if (arch.text_kind != "distilbert") {
        for (const auto& p : impl->net->textencoder->text_model->named_parameters())
            specs.push_back({"textencoder.text_model." + p.key(), p.value().sizes().vec(), DType::kF32});
        for (const auto& b : impl->net->textencoder->text_model->named_buffers())
            specs.push_back({"textencoder.text_model." + b.key(), b.value().sizes().vec(), DType::kF32});
    }
    CheckTensorsOptions check;
    check.allow_float_conversion = true;  // e.g. float16/bf16 weights of a shipped bundle
    // Constants we recompute (the release stores them): accepted, not used.
    check.ignored_prefixes = {"textencoder.sequence_pos_encoding.", "motionencoder.sequence_pos_encoding.",
                              "motiondecoder.sequence_pos_encoding.", "textencoder.text_model.embeddings.position_ids"};
    check_tensors(impl->bundle.weights, specs, check);

    for (auto& p : impl->net->named_parameters()) net::copy_bundle_tensor(impl->bundle.weights, p.key(), p.value());
    for (auto& b : impl->net->named_buffers())
        if (impl->bundle.weights.find(b.key())) net::copy_bundle_tensor(impl->bundle.weights, b.key(), b.value());

    if (hooks.load_backbone_files) hooks.load_backbone_files(*impl->net->textencoder->text_model, impl->bundle);
    if (params.bf16_text_encoder) impl->net->textencoder->text_model->set_bf16(true);
    if (params.bf16_decoder) impl->net->motiondecoder->set_bf16(true);
    // This model's weights never change from here on, so packed copies cannot go stale.
    impl->net->pack_for_inference();
    // The mapping is no longer needed: the weights live in the modules now.
    std::string empty_file(8, '\0');
    empty_file[0] = 2;  // header length 2: "{}"
    empty_file += "{}";
    impl->bundle.weights = SafeTensors::parse(empty_file, impl->bundle.weights.origin());
    impl->load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::unique_ptr<Temos>(new Temos(std::move(impl)));
}

const BundleConfig& Temos::config() const { return impl_->bundle.config; }
const std::string& Temos::bundle_dir() const { return impl_->bundle.dir; }
const TemosParams& Temos::params() const { return impl_->params; }
int Temos::latent_dim() const { return static_cast<int>(impl_->arch.latent_dim); }
double Temos::load_seconds() const { return impl_->load_seconds; }

std::string Temos::summary() const {
    const auto& a = impl_->arch;
    std::ostringstream s;
    s << "TEMOS, text encoder " << a.text_kind << " (width " << a.text_width << "), latent " << a.latent_dim << ", "
      << a.num_layers << " layers x " << a.num_heads << " heads, ff " << a.ff_size
      << decoder_queries_description(a);
    const double scale = impl_->bundle.config.sampling.text_sigma_scale;
    if (scale != 1.0) s << ", text sigma x" << scale;
    s << "; " << impl_->bundle.config.provenance;
    return s.str();
}

TextTokens Temos::tokenize(const std::string& text) const { return impl_->tokenizer(text); }

EncodedText Temos::encode_text(const std::string& text) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->set_threads();
    return impl_->encode_one(text);
}

std::vector<EncodedText> Temos::encode_texts(const std::vector<std::string>& texts) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->set_threads();
    if (texts.empty()) throw InputError("encode_texts: no text given");
    std::vector<EncodedText> out(texts.size());
    int64_t longest = 0;
    for (size_t i = 0; i < texts.size(); ++i) {
        out[i].text = texts[i];
        out[i].tokens = impl_->tokenizer(texts[i]);
        longest = std::max<int64_t>(longest, static_cast<int64_t>(out[i].tokens.ids.size()));
    }
    const int64_t B = static_cast<int64_t>(texts.size());
    auto ids = torch::zeros({B, longest}, torch::kInt64);  // [PAD] is id 0 in BERT's vocabulary
    auto valid = torch::zeros({B, longest}, torch::kBool);
    for (int64_t b = 0; b < B; ++b)
        for (size_t i = 0; i < out[b].tokens.ids.size(); ++i) {
            ids[b][static_cast<int64_t>(i)] = out[b].tokens.ids[i];
            valid[b][static_cast<int64_t>(i)] = true;
        }
    c10::InferenceMode guard;
    auto dist = impl_->net->textencoder->forward(ids, valid);
    for (int64_t b = 0; b < B; ++b) out[b].latent = impl_->text_gaussian(dist, b);
    return out;
}

LatentGaussian Temos::encode_motion(const Motion& motion) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->set_threads();
    return impl_->encode_motion(motion);
}

LatentGaussian Temos::encode_features(const std::vector<float>& normalised, int frames) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->set_threads();
    return impl_->encode_normalised(normalised, frames);
}

std::vector<std::vector<float>> Temos::sample_latents(const LatentGaussian& latent, const SampleOptions& o) const {
    if (o.samples < 1 || o.samples > kTemosMaxSamples)
        throw InputError("--samples: must be 1.." + std::to_string(kTemosMaxSamples) + ", got " + std::to_string(o.samples));
    if (!std::isfinite(o.fact) || o.fact < 0) throw InputError("--fact: must be a finite number >= 0");
    const int64_t D = impl_->arch.latent_dim;
    if (static_cast<int64_t>(latent.mu.size()) != D || static_cast<int64_t>(latent.sigma.size()) != D)
        throw InputError("sample: the latent distribution must have " + std::to_string(D) + " dimensions");
    std::vector<std::vector<float>> z(o.samples, latent.mu);
    if (o.mean) return z;
    // A private generator seeded like torch.manual_seed(seed): the same Mersenne Twister stream and
    // normal kernel as the default CPU generator, without touching global state.
    auto gen = at::make_generator<at::CPUGeneratorImpl>(static_cast<uint64_t>(o.seed));
    torch::Tensor eps;
    {
        c10::InferenceMode guard;
        eps = at::randn({o.samples, D}, gen, torch::TensorOptions().dtype(torch::kFloat32)).contiguous();
    }
    const float* e = eps.data_ptr<float>();
    for (int i = 0; i < o.samples; ++i)
        for (int64_t d = 0; d < D; ++d)
            z[i][d] = latent.mu[d] + static_cast<float>(o.fact) * latent.sigma[d] * e[i * D + d];
    return z;
}

std::vector<std::vector<float>> Temos::decode_features(const std::vector<std::vector<float>>& latents, int frames) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->set_threads();
    return impl_->decode_normalised(latents, frames);
}

std::vector<std::vector<float>> Temos::decode_features_padded(const std::vector<std::vector<float>>& latents,
                                                              const std::vector<int>& lengths) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->set_threads();
    if (lengths.size() != latents.size()) throw InputError("decode: one length per latent is needed");
    auto z = impl_->latents_tensor(latents);
    auto len = torch::empty({static_cast<int64_t>(lengths.size())}, torch::kInt64);
    int max_len = 0;
    for (size_t i = 0; i < lengths.size(); ++i) {
        if (lengths[i] < 1 || lengths[i] > kTemosMaxFrames) throw InputError("decode: length out of 1..5000");
        len[static_cast<int64_t>(i)] = lengths[i];
        max_len = std::max(max_len, lengths[i]);
    }
    c10::InferenceMode guard;
    auto feats = impl_->net->motiondecoder->forward(z, net::lengths_to_valid(len, max_len)).contiguous();
    std::vector<std::vector<float>> out(latents.size());
    const int64_t F = impl_->arch.nfeats;
    for (size_t i = 0; i < out.size(); ++i) {
        const float* p = feats[static_cast<int64_t>(i)].data_ptr<float>();
        out[i].assign(p, p + lengths[i] * F);
    }
    return out;
}

std::vector<Motion> Temos::decode(const std::vector<std::vector<float>>& latents, int frames) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->set_threads();
    return impl_->to_motions(impl_->decode_normalised(latents, frames), frames);
}

Generation Temos::generate(const std::string& text, const GenerateOptions& o, const std::function<bool()>& cancelled) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->set_threads();
    if (o.samples < 1 || o.samples > kTemosMaxSamples)
        throw InputError("--samples: must be 1.." + std::to_string(kTemosMaxSamples) + ", got " + std::to_string(o.samples));
    check_request_frames(o.frames);
    Generation g;
    g.text = impl_->encode_one(text);
    if (cancelled && cancelled()) return g;
    SampleOptions so = o;
    if (so.mean) so.samples = 1;  // z = mu: every sample would be the same motion
    g.latents = sample_latents(g.text.latent, so);
    g.motions = impl_->to_motions(impl_->decode_normalised(g.latents, o.frames), o.frames);
    for (size_t i = 0; i < g.motions.size(); ++i) {
        Motion& m = g.motions[i];
        m.label = o.mean ? "mean" : "#" + std::to_string(i + 1);
        m.provenance.source = "text";
        m.provenance.text = text;
        m.provenance.seed = o.mean ? -1 : o.seed;
        m.provenance.fact = o.mean ? 0.0f : static_cast<float>(o.fact);
        m.provenance.sample_index = static_cast<int>(i);
    }
    return g;
}

std::string LatentEndpoint::name() const {
    if (motion.frames() > 0) return motion.label;
    if (!motion_file.empty()) return std::filesystem::path(motion_file).filename().string();
    return text;
}

bool InterpolationOptions::operator<(const InterpolationOptions& o) const {
    return std::tie(spherical, use_mean, seed, fact, frames) < std::tie(o.spherical, o.use_mean, o.seed, o.fact, o.frames);
}

LatentGaussian Temos::encode_endpoint(const LatentEndpoint& end) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->set_threads();
    return impl_->endpoint(end);
}

std::vector<std::vector<float>> Temos::interpolation_latents(const LatentGaussian& a, const LatentGaussian& b,
                                                             const std::vector<double>& alphas,
                                                             const InterpolationOptions& o) const {
    if (o.use_mean) return interpolate_latents(a.mu, b.mu, alphas, o.spherical);
    // ONE eps for both ends: the same "diverse sample" seen from A and from B.
    SampleOptions so;
    so.samples = 1;
    so.seed = o.seed;
    so.fact = o.fact;
    return interpolate_latents(sample_latents(a, so)[0], sample_latents(b, so)[0], alphas, o.spherical);
}

Interpolation Temos::interpolate_encoded(const LatentGaussian& a, const LatentGaussian& b, const std::string& name_a,
                                         const std::string& name_b, const std::vector<double>& alphas,
                                         const InterpolationOptions& o) {
    check_request_frames(o.frames);
    Interpolation out;
    out.alphas = alphas;
    out.latents = interpolation_latents(a, b, alphas, o);
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->set_threads();
    out.motions = impl_->to_motions(impl_->decode_normalised(out.latents, o.frames), o.frames);
    for (size_t k = 0; k < out.motions.size(); ++k) {
        Motion& m = out.motions[k];
        char buf[32];
        std::snprintf(buf, sizeof buf, "alpha %.3g", alphas[k]);
        m.label = buf;
        m.provenance.source = "interpolation";
        m.provenance.text = name_a + " -> " + name_b;
        m.provenance.seed = o.use_mean ? -1 : o.seed;
        m.provenance.fact = o.use_mean ? 0.0f : static_cast<float>(o.fact);
        m.provenance.sample_index = static_cast<int>(k);
    }
    return out;
}

Interpolation Temos::interpolate(const LatentEndpoint& a, const LatentEndpoint& b, const InterpolationOptions& o) {
    const auto alphas = interpolation_alphas(o.steps);
    check_request_frames(o.frames);
    const LatentGaussian ga = encode_endpoint(a), gb = encode_endpoint(b);
    return interpolate_encoded(ga, gb, a.name(), b.name(), alphas, o);
}

}  // namespace tv
