// losses.cpp: the TEMOS losses of a batch and the validation limb speed (see train_torch.h).
#include "train/train_torch.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "motion/body_stats.h"
#include "motion/metrics.h"

namespace tv::training {

namespace F = torch::nn::functional;

namespace {

// KL(N(mu_q, s_q) || N(mu_p, s_p)) elementwise; the sum over the global batch's [N, latent]
// elements of these is torch.distributions' kl_divergence(...).mean() times N * latent.
torch::Tensor kl_normal(const torch::Tensor& mu_q, const torch::Tensor& logvar_q, const torch::Tensor& mu_p,
                        const torch::Tensor& logvar_p) {
    const auto var_q = torch::exp(logvar_q), var_p = torch::exp(logvar_p);
    return 0.5 * (logvar_p - logvar_q) + (var_q + (mu_q - mu_p).pow(2)) / (2 * var_p) - 0.5;
}

torch::Tensor kl_standard(const torch::Tensor& mu, const torch::Tensor& logvar) {
    return 0.5 * (-logvar) + (torch::exp(logvar) + mu.pow(2)) / 2 - 0.5;
}

torch::Tensor smooth_l1_sum(const torch::Tensor& a, const torch::Tensor& b) {
    return F::smooth_l1_loss(a, b, F::SmoothL1LossFuncOptions().reduction(torch::kSum));
}

// SmoothL1 between the frame-to-frame differences of decoded and real features, summed over the
// frame pairs where both frames are real (mean over the 64 dimensions); `inv_std` [64] scales each
// dimension's differences to unit std.
torch::Tensor velocity_loss_sum(const torch::Tensor& out, const torch::Tensor& target, const torch::Tensor& valid,
                                const torch::Tensor& inv_std) {
    const auto pair = valid.slice(1, 1).logical_and(valid.slice(1, 0, -1)).to(torch::kFloat32);  // [B, T-1]
    const auto d_out = (out.slice(1, 1) - out.slice(1, 0, -1)) * inv_std;
    const auto d_real = (target.slice(1, 1) - target.slice(1, 0, -1)) * inv_std;
    const auto per_pair =
        F::smooth_l1_loss(d_out, d_real, F::SmoothL1LossFuncOptions().reduction(torch::kNone)).mean(-1);
    return (per_pair * pair).sum();
}

// The root path on the floor [N, T, 2] that features [N, T, 64] (unnormalised) integrate to, in
// units; frames where `moves` [N, T] is 0 add nothing.
torch::Tensor integrated_trajectory(const torch::Tensor& f, const torch::Tensor& moves) {
    const auto theta = torch::cumsum(f.select(2, kFeatDTheta) * moves, 1);
    const auto c = torch::cos(theta), s = torch::sin(theta);
    const auto vx = f.select(2, kFeatVelX) * moves, vz = f.select(2, kFeatVelZ) * moves;
    return torch::stack({torch::cumsum(vx * c + vz * s, 1), torch::cumsum(-vx * s + vz * c, 1)}, 2);
}

// Frame 0 contributes nothing, as in the inverse transform; padded frames neither.
torch::Tensor moving_frames(const torch::Tensor& valid) {
    auto moves = valid.to(torch::kFloat32).clone();
    moves.select(1, 0).zero_();
    return moves;
}

// Sum over the moving frames of the distance, metres, between two root paths [N, T, 2] (units).
torch::Tensor path_distance_sum(const torch::Tensor& a, const torch::Tensor& b, const torch::Tensor& moves) {
    const auto d = (a - b) / kMetricsUnitsPerMetre;
    // The square root's gradient stays finite at 0 with the small offset (0.1 mm squared).
    return (torch::sqrt(d.pow(2).sum(2) + 1e-8) * moves).sum();
}

}  // namespace

torch::Tensor trajectory_loss_sum(const torch::Tensor& out, const torch::Tensor& target, const torch::Tensor& valid,
                                  const torch::Tensor& mean, const torch::Tensor& std) {
    const auto moves = moving_frames(valid);
    return path_distance_sum(integrated_trajectory(out * std + mean, moves),
                             integrated_trajectory(target * std + mean, moves), moves);
}

torch::Tensor trajectory_energy_sum(const torch::Tensor& sample_a, const torch::Tensor& sample_b,
                                    const torch::Tensor& target, const torch::Tensor& valid, const torch::Tensor& mean,
                                    const torch::Tensor& std, double repulsion) {
    const auto moves = moving_frames(valid);
    const auto a = integrated_trajectory(sample_a * std + mean, moves);
    const auto b = integrated_trajectory(sample_b * std + mean, moves);
    const auto real = integrated_trajectory(target * std + mean, moves);
    return 0.5 * (path_distance_sum(a, real, moves) + path_distance_sum(b, real, moves)) -
           0.5 * repulsion * path_distance_sum(a, b, moves);
}

namespace {

// Features [T, 64] of one decoded sequence (normalised) as a motion in the TEMOS frame.
Motion decoded_motion(const torch::Tensor& normalised, int frames, const FeatureStats& stats) {
    const auto values = normalised.slice(0, 0, frames).contiguous();
    Features f = make_features(frames);
    std::memcpy(f.values.data(), values.data_ptr<float>(), f.values.size() * sizeof(float));
    unnormalise_features(f, stats);
    return features_to_motion(f);
}

// Puts a module in evaluation mode for a scope, restoring its mode on the way out.
class EvalModeScope {
public:
    explicit EvalModeScope(torch::nn::Module& m) : module_(m), was_training_(m.is_training()) { m.eval(); }
    ~EvalModeScope() { module_.train(was_training_); }
    EvalModeScope(const EvalModeScope&) = delete;
    EvalModeScope& operator=(const EvalModeScope&) = delete;

private:
    torch::nn::Module& module_;
    bool was_training_;
};

// A latent sample mu + sigma * noise of a Gaussian given as mu and log variance.
torch::Tensor latent_sample(const torch::Tensor& mu, const torch::Tensor& logvar, const torch::Tensor& noise) {
    return mu + torch::exp(logvar / 2) * noise;
}

// The batch decoded from latents z [rows, latent] at its query positions.
torch::Tensor decode_batch(net::TemosNetImpl& model, const Batch& b, const torch::Tensor& z) {
    return model.motiondecoder->forward(z, b.valid, query_positions(model, b, z));
}

// Best-of-K text sampling (--text-samples): of the shard's K text noises per clip, the one whose
// decoding reconstructs the clip best, [rows, latent]. Chosen without gradient and with the decoder
// in evaluation mode (no dropout), so the choice depends on the noise alone; one noise at a time,
// so that memory does not grow with K.
torch::Tensor best_text_noise(net::TemosNetImpl& model, const Shard& shard, const torch::Tensor& mu,
                              const torch::Tensor& logvar, const torch::Tensor& dim_weights) {
    torch::NoGradGuard no_grad;
    const EvalModeScope eval_mode(*model.motiondecoder);
    const auto& b = shard.batch;
    const auto error_of = [&](const torch::Tensor& noise) {  // [R]
        return reconstruction_errors(decode_batch(model, b, latent_sample(mu, logvar, noise)), b.features,
                                     dim_weights);
    };
    auto best_noise = shard.noise_text;
    auto best_error = error_of(best_noise);
    for (int64_t k = 0; k < shard.more_noise_text.size(1); ++k) {
        const auto noise = shard.more_noise_text.select(1, k);
        const auto error = error_of(noise);
        const auto better = error < best_error;  // [R]; ties keep the earlier noise
        best_noise = torch::where(better.unsqueeze(1), noise, best_noise);
        best_error = torch::where(better, error, best_error);
    }
    return best_noise;
}

}  // namespace

double tempo_reference_frames(int64_t latent_dim) {
    constexpr double kStrideFrames = 14.0;
    double best = 0;
    for (int64_t i = 0; 2 * i < latent_dim; ++i) {
        const double period = 2 * M_PI * std::pow(10000.0, 2.0 * static_cast<double>(i) / static_cast<double>(latent_dim));
        if (best == 0 || std::abs(std::log(period / kStrideFrames)) < std::abs(std::log(best / kStrideFrames)))
            best = period;
    }
    return best;
}

double tempo_reach(double tempo_range) { return 0.95 * std::log(tempo_range); }

torch::Tensor query_positions(net::TemosNetImpl& model, const Batch& b, const torch::Tensor& z) {
    if (!b.warped_positions.defined()) return {};
    const auto tempo = model.motiondecoder->tempo_positions(z, b.valid.size(1));
    return torch::where(b.has_warp.unsqueeze(1), b.warped_positions, tempo);
}

torch::Tensor reconstruction_dim_weights(double limb_weight) {
    if (limb_weight == 1.0) return {};
    std::vector<float> w(kNumFeatures, 1.0f);
    for (int joint : kLimbEndJoints)
        for (int k = 0; k < 3; ++k) w[local_feature_dim(joint) + k] = static_cast<float>(limb_weight);
    return torch::tensor(w);
}

torch::Tensor reconstruction_errors(const torch::Tensor& out, const torch::Tensor& target,
                                    const torch::Tensor& dim_weights) {
    auto error = F::smooth_l1_loss(out, target, F::SmoothL1LossFuncOptions().reduction(torch::kNone));
    if (dim_weights.defined()) error = error * dim_weights;
    return error.sum({1, 2});
}

torch::Tensor reconstruction_sum(const torch::Tensor& out, const torch::Tensor& target,
                                 const torch::Tensor& dim_weights) {
    if (!dim_weights.defined()) return smooth_l1_sum(out, target);
    return reconstruction_errors(out, target, dim_weights).sum();
}

torch::Tensor velocity_inverse_std(const MotionDataset& ds, const std::vector<int>& clips) {
    std::array<double, kNumFeatures> sum{}, sum2{};
    long long n = 0;
    for (int i : clips)
        for (const Features* f : {&ds.clips[i].features, &ds.clips[i].mirrored})
            for (int t = 0; t + 1 < f->frames; ++t, ++n)
                for (int d = 0; d < kNumFeatures; ++d) {
                    const double v = (f->at(t + 1, d) - f->at(t, d)) / (ds.stats.std[d] + 1e-12);
                    sum[d] += v;
                    sum2[d] += v * v;
                }
    std::vector<float> inv(kNumFeatures, 1.0f);
    for (int d = 0; d < kNumFeatures && n > 1; ++d) {
        const double var = (sum2[d] - sum[d] * sum[d] / n) / (n - 1);
        inv[d] = static_cast<float>(1.0 / std::max(std::sqrt(std::max(var, 0.0)), 1e-3));
    }
    return torch::tensor(inv);
}

Losses compute_losses(net::TemosNetImpl& model, const Shard& shard, const TrainOptions& o,
                      const LossConstants& constants) {
    const Batch& batch = shard.batch;
    const BatchNorms& n = shard.norms;
    const auto dim_weights = reconstruction_dim_weights(o.limb_weight);
    const auto dt = model.textencoder->head(batch.words, batch.words_valid);
    const auto dm = model.motionencoder->forward(batch.features, batch.valid);
    const auto noise_text = shard.more_noise_text.defined()
                                ? best_text_noise(model, shard, dt.mu, dt.logvar, dim_weights)
                                : shard.noise_text;
    const auto zt = latent_sample(dt.mu, dt.logvar, noise_text);
    const auto zm = latent_sample(dm.mu, dm.logvar, shard.noise_motion);
    const auto out_t = decode_batch(model, batch, zt);
    const auto out_m = decode_batch(model, batch, zm);
    // Each term is this shard's part of the global batch's mean: summed over the shard and divided
    // by the global count, so that the ranks' terms (and gradients) add up to the mean over the
    // whole global batch. With one rank these are the plain means of the paper's recipe.
    // Official quirk kept: the reconstruction mean runs over the padded [N, T, 64] tensor, padded
    // frames included (they are 0 in both, the decoder masks its output), T the longest clip.
    const double feature_elements = n.padded_frames * kNumFeatures;
    const double latent_elements = n.clips * static_cast<double>(dt.mu.size(1));
    Losses l;
    l.decoded_text = out_t;
    l.motion_mu = dm.mu;
    l.rec_text = reconstruction_sum(out_t, batch.features, dim_weights) / feature_elements;
    l.rec_motion = reconstruction_sum(out_m, batch.features, dim_weights) / feature_elements;
    l.kl = (kl_normal(dt.mu, dt.logvar, dm.mu, dm.logvar).sum() + kl_normal(dm.mu, dm.logvar, dt.mu, dt.logvar).sum() +
            kl_standard(dt.mu, dt.logvar).sum() + kl_standard(dm.mu, dm.logvar).sum()) /
           latent_elements;
    l.latent = smooth_l1_sum(zt, zm) / latent_elements;
    l.total = o.text_rec_weight * l.rec_text + l.rec_motion + o.kl_weight * l.kl + o.latent_weight * l.latent;
    const double frame_pairs = std::max(1.0, n.velocity_pairs);
    if (o.velocity_weight > 0) {
        l.velocity = (velocity_loss_sum(out_t, batch.features, batch.valid, constants.velocity_inv_std) +
                      velocity_loss_sum(out_m, batch.features, batch.valid, constants.velocity_inv_std)) /
                     frame_pairs;
        l.total = l.total + o.velocity_weight * l.velocity;
    } else {
        l.velocity = torch::zeros({});
    }
    // Computed whatever its weight, so that every run's log says how far its root paths drift
    // (without a gradient when it is only logged).
    if (constants.feature_mean.defined()) {
        const auto& mean = constants.feature_mean;
        const auto& std = constants.feature_std;
        const bool trained = o.trajectory_weight > 0;
        const bool on_samples = trained && !o.trajectory_of_means;
        // Validation shards draw one text noise (their losses compare with runs without
        // --text-samples): there the text term is the one without the energy score.
        const bool energy = o.trajectory_energy && shard.more_noise_text.defined();
        const bool text_on_samples = on_samples && !energy;
        const auto& f = batch.features;
        const auto path_loss = [&](const torch::Tensor& out) {
            return trajectory_loss_sum(out, f, batch.valid, mean, std);
        };
        const auto text = path_loss(text_on_samples ? out_t : out_t.detach());
        const auto motion = path_loss(on_samples ? out_m : out_m.detach());
        // The logged term is always the samples' (comparable between runs); the trained one may be
        // the means' or the text samples' energy score.
        l.trajectory = (text + motion) / (2 * frame_pairs);
        if (trained) {
            const auto trained_term = [&](const torch::Tensor& samples_term, const torch::Tensor& mu) {
                return on_samples ? samples_term : path_loss(decode_batch(model, batch, mu));
            };
            const auto text_term = [&] {
                if (!energy) return trained_term(text, dt.mu);
                // Two plain draws from the text distribution: the first two noises, whichever
                // of them best_text_noise chose.
                const auto draw = [&](const torch::Tensor& noise) {
                    return decode_batch(model, batch, latent_sample(dt.mu, dt.logvar, noise));
                };
                return trajectory_energy_sum(draw(shard.noise_text), draw(shard.more_noise_text.select(1, 0)), f,
                                             batch.valid, mean, std, o.trajectory_repulsion);
            };
            const auto motion_term = trained_term(motion, dm.mu);
            l.total = l.total + o.trajectory_weight * (o.trajectory_motion_only
                                                           ? motion_term / frame_pairs
                                                           : (text_term() + motion_term) / (2 * frame_pairs));
        }
    } else {
        l.trajectory = torch::zeros({});
    }
    if (model.motiondecoder->query_tempo) {
        // Both paths' tempo follows the clip's own cycle (squared error of log tempo, periodic
        // clips only; targets kept inside the tempo's range, tempo_reach). Learnt from the
        // reconstruction alone, through sin(t * r * w), the tempo stayed within 2 % of 1: every
        // cycle of phase error is another local minimum. Validation clips are not phase-aligned
        // and have no cycle, so the validation loss stays comparable with runs without a tempo.
        const double log_reference = std::log(tempo_reference_frames(model.motiondecoder->arch.latent_dim));
        const double reach = tempo_reach(model.motiondecoder->arch.decoder_tempo_range);
        const auto target = (log_reference - batch.log_cycle_frames).clamp(-reach, reach);
        const auto error = [&](const torch::Tensor& z) {
            return ((model.motiondecoder->log_tempo(z).squeeze(1) - target).pow(2) * batch.has_cycle).sum();
        };
        l.tempo = (error(zt) + error(zm)) / n.clips;
        l.total = l.total + l.tempo;
    } else {
        l.tempo = torch::zeros({});
    }
    return l;
}

LimbSpeedSums validation_limb_speeds(net::TemosNetImpl& model, const Shard& shard, const Losses& losses,
                                     const std::vector<Sample>& samples, const FeatureStats& stats) {
    const Batch& b = shard.batch;
    const auto out_m = decode_batch(model, b, losses.motion_mu);
    const auto& out_t = losses.decoded_text;
    LimbSpeedSums sums;
    for (size_t k = 0; k < shard.rows.size(); ++k) {
        const int T = samples[shard.rows[k]].frames;
        const auto idx = static_cast<int64_t>(k);
        sums.real += body_stats(decoded_motion(b.features[idx], T, stats)).limb_speed;
        sums.motion_path += body_stats(decoded_motion(out_m[idx], T, stats)).limb_speed;
        sums.text_path += body_stats(decoded_motion(out_t[idx], T, stats)).limb_speed;
    }
    return sums;
}

}  // namespace tv::training
