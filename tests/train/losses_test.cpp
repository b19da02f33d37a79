// The limb-weighted reconstruction loss (train --limb-weight): weight 1 is the paper's plain
// SmoothL1 sum, and an error in a wrist or ankle coordinate counts W times while any other dim
// counts once. Best-of-K text sampling (train --text-samples): the text path's loss is, clip by
// clip, that of the best of its K noises. The decoder tempo (train --decoder-tempo) is taught each
// periodic clip's cycle length. The root path loss (train --trajectory-weight) integrates the
// root's path as the inverse feature transform does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <torch/torch.h>

#include "motion/body_stats.h"
#include "model/glove_backbone.h"
#include "motion/features.h"
#include "tests/motion/synthetic_motion.h"
#include "train/train_torch.h"

namespace tv::training {
namespace {

// SmoothL1 of an error of 0.5 (inside its quadratic part): 0.5 * 0.5^2.
constexpr double kLossOfHalf = 0.125;

torch::Tensor with_error_at(int dim) {
    auto x = torch::zeros({2, 5, kNumFeatures});
    x.index_put_({1, 3, dim}, 0.5);
    return x;
}

TEST(Losses, LimbWeightCountsTheWristsAndAnklesOnly) {
    const auto target = torch::zeros({2, 5, kNumFeatures});
    EXPECT_FALSE(reconstruction_dim_weights(1.0).defined());
    const auto w = reconstruction_dim_weights(4.0);
    ASSERT_EQ(w.numel(), kNumFeatures);
    EXPECT_DOUBLE_EQ(w.sum().item<double>(), kNumFeatures + 3.0 * 12);  // 12 dims at 4 instead of 1

    for (int joint = 1; joint < kNumJoints; ++joint) {
        const bool limb_end = std::find(kLimbEndJoints.begin(), kLimbEndJoints.end(), joint) != kLimbEndJoints.end();
        for (int k = 0; k < 3; ++k) {
            const auto out = with_error_at(local_feature_dim(joint) + k);
            EXPECT_DOUBLE_EQ(reconstruction_sum(out, target, {}).item<double>(), kLossOfHalf);
            EXPECT_NEAR(reconstruction_sum(out, target, w).item<double>(), (limb_end ? 4 : 1) * kLossOfHalf, 1e-9)
                << "joint " << joint << " axis " << k;
        }
    }
    for (int dim : {kFeatRootHeight, kFeatDTheta, kFeatVelX, kFeatVelZ})
        EXPECT_NEAR(reconstruction_sum(with_error_at(dim), target, w).item<double>(), kLossOfHalf, 1e-9) << dim;
}

// Normalised features [T, 64] of a motion, as a tensor.
torch::Tensor normalised_tensor(const Motion& m, const torch::Tensor& mean, const torch::Tensor& std) {
    const Features f = motion_to_features(m);
    return (torch::tensor(f.values).reshape({f.frames, kNumFeatures}) - mean) / std;
}

TEST(Losses, TrajectoryLossIsTheDistanceBetweenTheIntegratedRootPaths) {
    const int T = 40, valid_frames_of_second = 25;
    const Motion a = test::wandering_motion(T, 1), b = test::wandering_motion(T, 2);
    torch::manual_seed(3);
    const auto mean = torch::randn({kNumFeatures}), std = torch::rand({kNumFeatures}) + 0.5;
    auto out = torch::stack({normalised_tensor(a, mean, std), normalised_tensor(b, mean, std)});
    const auto target = torch::stack({normalised_tensor(b, mean, std), normalised_tensor(a, mean, std)});
    auto valid = torch::ones({2, T}, torch::kBool);
    valid.index_put_({1, torch::indexing::Slice(valid_frames_of_second)}, false);
    // Whatever a decoder puts on padded frames counts for nothing.
    out.index_put_({1, torch::indexing::Slice(valid_frames_of_second)}, 1e3);

    // The same distances from the inverse transform of motion/features.h (both paths start at the
    // origin, heading 0).
    const Motion pa = features_to_motion(motion_to_features(a)), pb = features_to_motion(motion_to_features(b));
    double expected = 0;
    for (int t = 1; t < T; ++t) {
        const glm::vec3 d = pa.at(t, kRoot) - pb.at(t, kRoot);
        const double metres = std::hypot(d.x, d.z) / 1000.0;
        expected += metres * (t < valid_frames_of_second ? 2 : 1);
    }
    ASSERT_GT(expected, 1.0);
    EXPECT_NEAR(trajectory_loss_sum(out, target, valid, mean, std).item<double>(), expected, 1e-3 * expected);
    // A path against itself: nothing but the offset under the square root (0.1 mm per frame).
    const double compared_frames = (T - 1) + (valid_frames_of_second - 1);
    EXPECT_NEAR(trajectory_loss_sum(target, target, valid, mean, std).item<double>(), 1e-4 * compared_frames, 1e-6);
}

// A tiny GloVe TEMOS (latent 16), as the trainer builds it.
TemosArch tiny_glove_arch() {
    net::register_glove_backbone();
    TemosArch arch;
    arch.latent_dim = 16;
    arch.ff_size = 32;
    arch.num_layers = 1;
    arch.num_heads = 2;
    arch.text_kind = "glove";
    arch.text_width = kGloveDim;
    return arch;
}

TEST(Losses, BestOfKTextSamplesTakesEachClipsBestNoise) {
    torch::manual_seed(3);
    net::TemosNet model(tiny_glove_arch());
    model->eval();  // no dropout, so that every decoding below is the same function

    std::mt19937_64 rng(5);
    std::normal_distribution<float> normal;
    std::vector<Features> clips;
    for (int frames : {12, 20, 16, 9}) {
        clips.push_back(make_features(frames));
        for (float& v : clips.back().values) v = normal(rng);
    }
    std::vector<Sample> samples;
    for (size_t i = 0; i < clips.size(); ++i)
        samples.push_back(Sample{&clips[i], {1, 2 + static_cast<int>(i)}, 0, clips[i].frames});
    FeatureStats stats;
    stats.std.fill(1.0f);
    const auto table = torch::randn({8, kGloveDim});
    TrainOptions o;
    o.limb_weight = 4.0;
    const auto w = reconstruction_dim_weights(o.limb_weight);
    const int k = 3;

    const Shard shard = make_shard(samples, 0, 1, stats, table, 16, 11, k);
    ASSERT_EQ(shard.more_noise_text.sizes(), (std::vector<int64_t>{4, k - 1, 16}));
    EXPECT_TRUE(make_shard(samples, 0, 1, stats, table, 16, 11).noise_text.equal(shard.noise_text));  // same stream
    const Losses best = compute_losses(*model, shard, o, {});
    model->train();  // the choice is made without dropout, and the mode is given back
    EXPECT_TRUE(compute_losses(*model, shard, o, {}).decoded_text.defined());
    EXPECT_TRUE(model->motiondecoder->is_training());
    model->eval();

    // Each noise alone, as a one-sample shard.
    std::vector<torch::Tensor> errors;
    for (int i = 0; i < k; ++i) {
        Shard one = shard;
        one.noise_text = i == 0 ? shard.noise_text : shard.more_noise_text.select(1, i - 1).contiguous();
        one.more_noise_text = torch::Tensor();
        errors.push_back(reconstruction_errors(compute_losses(*model, one, o, {}).decoded_text, shard.batch.features, w));
    }
    const auto all = torch::stack(errors, 1);  // [B, K]
    const auto best_errors = reconstruction_errors(best.decoded_text, shard.batch.features, w);
    EXPECT_TRUE(torch::allclose(best_errors, std::get<0>(all.min(1)), 1e-5, 1e-6)) << all << best_errors;
    // The example is one where the clips' best noises differ, and where best-of-K gains.
    const auto chosen = std::get<1>(all.min(1));
    EXPECT_FALSE((chosen == chosen[0]).all().item<bool>()) << all;
    EXPECT_LT(best.rec_text.item<double>(), 0.99 * (errors[0].sum().item<double>() / (4.0 * 20 * kNumFeatures)));
}

// Two clips of random features (texts of one and two words) in one shard with `text_samples`
// noises per clip, and the constants of a root path of 50 units per frame (a metre in 20 frames).
struct RandomPathBatch {
    std::vector<Features> clips;
    Shard shard;
    LossConstants constants;
};

RandomPathBatch random_path_batch(uint64_t seed, int frames_a, int frames_b, int text_samples = 1) {
    RandomPathBatch r;
    std::mt19937_64 rng(seed);
    std::normal_distribution<float> normal;
    for (int frames : {frames_a, frames_b}) {
        r.clips.push_back(make_features(frames));
        for (float& v : r.clips.back().values) v = normal(rng);
    }
    const std::vector<Sample> samples = {Sample{&r.clips[0], {1}, 0, frames_a},
                                         Sample{&r.clips[1], {2, 3}, 0, frames_b}};
    FeatureStats stats;
    stats.std.fill(1.0f);
    r.shard = make_shard(samples, 0, 1, stats, torch::randn({4, kGloveDim}), 16, 5, text_samples);
    r.constants.feature_mean = torch::zeros({kNumFeatures});
    r.constants.feature_std = torch::full({kNumFeatures}, 50.0f);
    return r;
}

TEST(Losses, TrajectoryWeightAddsTheRootPathLossOfBothPathsOfTheMotionPathOrOfTheMeans) {
    torch::manual_seed(4);
    net::TemosNet model(tiny_glove_arch());
    model->eval();
    const RandomPathBatch random = random_path_batch(2, 14, 9);
    const Shard& shard = random.shard;
    const LossConstants& constants = random.constants;
    const auto& b = shard.batch;
    const Losses plain = compute_losses(*model, shard, TrainOptions{}, constants);
    const double frames_after_the_first = 13 + 8;
    const double text = trajectory_loss_sum(plain.decoded_text, b.features, b.valid, constants.feature_mean,
                                            constants.feature_std).item<double>();
    ASSERT_GT(text, 0.1);
    // At weight 0 it is logged (the mean over both paths' frames, below) and added to nothing.
    TrainOptions o;
    o.trajectory_weight = 2.0;
    const Losses both = compute_losses(*model, shard, o, constants);
    EXPECT_NEAR(both.total.item<double>() - plain.total.item<double>(), 2.0 * plain.trajectory.item<double>(), 1e-4);
    o.trajectory_motion_only = true;
    const Losses motion = compute_losses(*model, shard, o, constants);
    const double motion_part = 2 * plain.trajectory.item<double>() - text / frames_after_the_first;
    EXPECT_NEAR(motion.total.item<double>() - plain.total.item<double>(), 2.0 * motion_part, 1e-4);
    // On the latent means' decodes: with no noise the samples are the means, so the total is the
    // samples' one; with noise it is another, and the logged term stays the samples'.
    o.trajectory_motion_only = false;
    const Losses on_samples = compute_losses(*model, shard, o, constants);
    o.trajectory_of_means = true;
    const Losses on_means = compute_losses(*model, shard, o, constants);
    EXPECT_GT(std::abs(on_means.total.item<double>() - on_samples.total.item<double>()), 1e-3);
    EXPECT_NEAR(on_means.trajectory.item<double>(), plain.trajectory.item<double>(), 1e-6);
    Shard noiseless = shard;
    noiseless.noise_text = torch::zeros_like(shard.noise_text);
    noiseless.noise_motion = torch::zeros_like(shard.noise_motion);
    const double means_total = compute_losses(*model, noiseless, o, constants).total.item<double>();
    o.trajectory_of_means = false;
    EXPECT_NEAR(means_total, compute_losses(*model, noiseless, o, constants).total.item<double>(), 1e-5);
    // Without the data's statistics there is no loss.
    EXPECT_EQ(compute_losses(*model, shard, o, {}).trajectory.item<double>(), 0.0);
}

TEST(Losses, TrajectoryEnergyIsTheEnergyScoreOfTwoTextSamples) {
    torch::manual_seed(5);
    net::TemosNet model(tiny_glove_arch());
    model->eval();
    const RandomPathBatch random = random_path_batch(3, 12, 8, 3);
    const Shard& shard = random.shard;
    const LossConstants& constants = random.constants;
    ASSERT_TRUE(shard.more_noise_text.defined());
    const auto& b = shard.batch;
    const auto& mean = constants.feature_mean;
    const auto& scale = constants.feature_std;
    const auto distance = [&](const torch::Tensor& x, const torch::Tensor& y) {
        return trajectory_loss_sum(x, y, b.valid, mean, scale).item<double>();
    };
    // The text path's two plain draws, decoded as compute_losses does (no tempo, no dropout).
    const auto dt = model->textencoder->head(b.words, b.words_valid);
    const auto sigma = torch::exp(dt.logvar / 2);
    const auto a = model->motiondecoder->forward(dt.mu + sigma * shard.noise_text, b.valid);
    const auto c = model->motiondecoder->forward(dt.mu + sigma * shard.more_noise_text.select(1, 0), b.valid);
    ASSERT_GT(distance(a, c), 1e-2);  // the two draws take different paths
    const double energy = trajectory_energy_sum(a, c, b.features, b.valid, mean, scale).item<double>();
    EXPECT_NEAR(energy, 0.5 * (distance(a, b.features) + distance(c, b.features)) - 0.5 * distance(a, c), 1e-4);
    // A weaker push between them (--trajectory-repulsion).
    EXPECT_NEAR(trajectory_energy_sum(a, c, b.features, b.valid, mean, scale, 0.25).item<double>(),
                0.5 * (distance(a, b.features) + distance(c, b.features)) - 0.125 * distance(a, c), 1e-4);
    // One sample twice: the score is that sample's distance (less half of |a - a|, which is the
    // square root's 0.1 mm offset in each of the 11 + 7 frames).
    const double frame_pairs = 11 + 7;
    EXPECT_NEAR(trajectory_energy_sum(a, a, b.features, b.valid, mean, scale).item<double>(),
                distance(a, b.features) - 0.5 * 1e-4 * frame_pairs, 1e-5);

    // In compute_losses: the text path's term is the score, the motion path's the samples'; the
    // logged term stays the samples'.
    const Losses plain = compute_losses(*model, shard, TrainOptions{}, constants);
    TrainOptions o;
    o.trajectory_weight = 2.0;
    o.trajectory_energy = true;
    const Losses scored = compute_losses(*model, shard, o, constants);
    const double text_logged = distance(plain.decoded_text, b.features);
    const double motion = 2 * frame_pairs * plain.trajectory.item<double>() - text_logged;
    EXPECT_NEAR(scored.total.item<double>() - plain.total.item<double>(),
                2.0 * (energy + motion) / (2 * frame_pairs), 1e-4);
    EXPECT_NEAR(scored.trajectory.item<double>(), plain.trajectory.item<double>(), 1e-6);
    // The score trains the text encoder: the gradient of its difference from the plain losses
    // (which share every other term) reaches the text encoder's weights.
    const auto text_encoder_gradient = [&](const torch::Tensor& loss) {
        model->zero_grad();
        loss.backward();
        double sum = 0;
        for (const auto& p : model->textencoder->parameters())
            if (p.grad().defined()) sum += p.grad().abs().sum().item<double>();
        return sum;
    };
    const double plain_gradient = text_encoder_gradient(compute_losses(*model, shard, TrainOptions{}, constants).total);
    EXPECT_GT(text_encoder_gradient(scored.total - plain.total), 1e-3 * plain_gradient);

    // A shard of one text noise (as validation's) takes the samples' term without the score,
    // with its gradient.
    const RandomPathBatch single = random_path_batch(3, 12, 8);
    const Losses single_plain = compute_losses(*model, single.shard, TrainOptions{}, single.constants);
    const Losses single_scored = compute_losses(*model, single.shard, o, single.constants);
    EXPECT_NEAR(single_scored.total.item<double>() - single_plain.total.item<double>(),
                2.0 * single_plain.trajectory.item<double>(), 1e-4);
    EXPECT_GT(text_encoder_gradient(single_scored.total - single_plain.total), 1e-3 * plain_gradient);
}

TEST(Losses, TempoIsTaughtTheClipsCycleLength) {
    TemosArch arch = tiny_glove_arch();
    arch.decoder_query_film = arch.decoder_query_tempo = true;
    net::TemosNet model(arch);

    Features periodic = make_features(60), still = make_features(30);
    std::mt19937_64 rng(1);
    // Cycle starts 12 frames apart but one gap of 14: the median gap is the cycle.
    const Sample cyclic = make_sample(&periodic, {1}, 0, rng, {4, 16, 28, 42, 54});
    EXPECT_EQ(cyclic.cycle_frames, 12.0);
    EXPECT_EQ(make_sample(&still, {1}, 0, rng).cycle_frames, 0.0);

    FeatureStats stats;
    stats.std.fill(1.0f);
    const Shard shard = make_shard({cyclic, make_sample(&still, {2}, 0, rng)}, 0, 1, stats,
                                   torch::randn({4, kGloveDim}), 16, 3);
    EXPECT_NEAR(shard.batch.log_cycle_frames[0].item<double>(), std::log(12.0), 1e-6);
    // Tempo 1 is the period of one of the encoding's channels, 2 pi 10000^(2i / D), near 14 frames.
    EXPECT_NEAR(tempo_reference_frames(128), 2 * M_PI * std::pow(10000.0, 12.0 / 128), 1e-9);
    EXPECT_NEAR(tempo_reference_frames(16), 2 * M_PI * std::pow(10000.0, 2.0 / 16), 1e-9);  // 19.9 vs 6.3 or 62.8
    const double target = std::log(tempo_reference_frames(16) / 12.0);
    EXPECT_EQ(shard.batch.has_cycle[1].item<float>(), 0.0f);
    // At tempo 1 (the zero-initialised start) both paths miss by the whole target, for the
    // periodic clip only; the mean runs over both clips.
    const Losses l = compute_losses(*model, shard, TrainOptions{}, {});
    EXPECT_NEAR(l.tempo.item<double>(), 2 * target * target / 2, 1e-6);
    // The loss pulls the tempo towards the clip's (here up: 19.9 / 12 > 1).
    l.tempo.backward();
    EXPECT_LT(model->motiondecoder->query_tempo->bias.grad().item<double>(), 0.0);
}

TEST(Losses, AWiderTempoRangeReachesFasterCycles) {
    // Cycles of 5 frames (a fast hand wave). Warped against a reference of 12 they need rate 2.4,
    // beyond the range 1/2..2 (at most exp(0.95 ln 2) = 1.93) but inside 1/5..5 (4.6).
    Features periodic = make_features(40);
    const std::vector<int> starts = {2, 7, 12, 17, 22, 27, 32};
    EXPECT_TRUE(tempo_warped_positions(starts, 2, 20, {12.0, tempo_reach(2.0)}).empty());
    const auto wide = tempo_warped_positions(starts, 2, 20, {12.0, tempo_reach(5.0)});
    ASSERT_EQ(wide.size(), 20u);
    EXPECT_FLOAT_EQ(wide[5], 12.0f);  // the next start, one reference cycle on
    EXPECT_FLOAT_EQ(wide[10], 24.0f);

    std::mt19937_64 rng(1);
    FeatureStats stats;
    stats.std.fill(1.0f);
    const Shard shard = make_shard({make_sample(&periodic, {1}, 0, rng, starts)}, 0, 1, stats,
                                   torch::randn({4, kGloveDim}), 16, 3);
    // The tempo's target, log(19.9 / 5) = 1.38: clamped to 0.95 ln 2 = 0.66 at range 2, reached
    // at range 5 (0.95 ln 5 = 1.53).
    const double wanted = std::log(tempo_reference_frames(16) / 5.0);
    ASSERT_GT(wanted, tempo_reach(2.0));
    ASSERT_LT(wanted, tempo_reach(5.0));
    for (const double range : {2.0, 5.0}) {
        TemosArch arch = tiny_glove_arch();
        arch.decoder_query_film = arch.decoder_query_tempo = true;
        arch.decoder_tempo_range = range;
        net::TemosNet model(arch);
        // At tempo 1 (the zero-initialised start) both paths miss by the whole target.
        const double target = range == 2.0 ? tempo_reach(2.0) : wanted;
        EXPECT_NEAR(compute_losses(*model, shard, TrainOptions{}, {}).tempo.item<double>(), 2 * target * target, 1e-5)
            << "range " << range;
        // The tempo itself saturates at R.
        torch::NoGradGuard no_grad;
        model->motiondecoder->query_tempo->bias.fill_(20.0);
        const auto tempo = torch::exp(model->motiondecoder->log_tempo(torch::zeros({1, arch.latent_dim})));
        EXPECT_NEAR(tempo.item<double>(), range, 1e-4);
    }
    EXPECT_NEAR(tempo_reach(5.0), 0.95 * std::log(5.0), 1e-12);
}

TEST(Losses, PhaseWarpDecodesPeriodicClipsOnTheirOwnTime) {
    TemosArch arch = tiny_glove_arch();
    arch.decoder_query_film = arch.decoder_query_tempo = true;
    net::TemosNet model(arch);
    model->eval();  // no dropout: decodings comparable

    Features periodic = make_features(60), still = make_features(30);
    std::mt19937_64 rng(1);
    const std::vector<int> starts = {4, 14, 28, 40};  // cycles of 10, 14, 12 frames
    const Sample warped = make_sample(&periodic, {1}, 0, rng, starts, {12.0, tempo_reach(2.0)});
    ASSERT_EQ(warped.warped_positions.size(), static_cast<size_t>(warped.frames));
    // The next cycle start is 12 units (one reference cycle) after the window's first frame; after
    // the last start, time runs at the median cycle's rate, 1 unit per frame.
    const auto next = std::upper_bound(starts.begin(), starts.end(), warped.start);
    if (next != starts.end())
        EXPECT_FLOAT_EQ(warped.warped_positions[*next - warped.start], 12.0f) << "start " << warped.start;
    else
        EXPECT_FLOAT_EQ(warped.warped_positions[10], 10.0f);
    EXPECT_TRUE(make_sample(&periodic, {1}, 0, rng, starts).warped_positions.empty()) << "no reference, no warp";
    EXPECT_TRUE(make_sample(&still, {1}, 0, rng, {}, {12.0, tempo_reach(2.0)}).warped_positions.empty())
        << "no cycle, no warp";

    FeatureStats stats;
    stats.std.fill(1.0f);
    const Batch batch = make_batch({warped, make_sample(&still, {2}, 0, rng, {}, {12.0, tempo_reach(2.0)})}, stats,
                                   torch::randn({4, kGloveDim}));
    ASSERT_TRUE(batch.has_warp.defined());
    EXPECT_TRUE(batch.has_warp[0].item<bool>());
    EXPECT_FALSE(batch.has_warp[1].item<bool>());
    for (int t = 0; t < warped.frames; t += 7)
        EXPECT_FLOAT_EQ(batch.warped_positions[0][t].item<float>(), warped.warped_positions[t]);
    EXPECT_FALSE(make_batch({make_sample(&still, {2}, 0, rng)}, stats, torch::randn({4, kGloveDim})).has_warp.defined());

    // Given positions replace t * r(z): the tempo's own positions decode as without any, and the
    // warped ones decode differently.
    torch::NoGradGuard no_grad;
    const auto z = torch::randn({2, arch.latent_dim});
    model->motiondecoder->query_tempo->bias.fill_(0.3);
    const auto plain = model->motiondecoder->forward(z, batch.valid);
    const auto at_tempo = model->motiondecoder->forward(z, batch.valid, model->motiondecoder->tempo_positions(z, batch.valid.size(1)));
    EXPECT_TRUE(torch::allclose(plain, at_tempo, 1e-5, 1e-6));
    const auto warp = model->motiondecoder->forward(z, batch.valid, batch.warped_positions);
    EXPECT_FALSE(torch::allclose(plain[0], warp[0], 1e-3, 1e-3));

    // What the losses decode at: the warped clip at its own positions, the other at t * r(z).
    const auto positions = query_positions(*model, batch, z);
    EXPECT_TRUE(torch::equal(positions[0], batch.warped_positions[0]));
    EXPECT_TRUE(torch::allclose(positions[1], model->motiondecoder->tempo_positions(z, batch.valid.size(1))[1]));
    const Batch unwarped = make_batch({make_sample(&still, {2}, 0, rng)}, stats, torch::randn({4, kGloveDim}));
    EXPECT_FALSE(query_positions(*model, unwarped, z.slice(0, 0, 1)).defined());
    // The losses follow: the same clips with and without the warp reconstruct differently.
    std::mt19937_64 a(5), b(5);
    const auto shard_of = [&](std::mt19937_64& r, const WarpTime& warp) {
        return make_shard({make_sample(&periodic, {1}, 0, r, starts, warp), make_sample(&still, {2}, 0, r)}, 0, 1,
                          stats, torch::randn({4, kGloveDim}), arch.latent_dim, 3);
    };
    const Losses with_warp = compute_losses(*model, shard_of(a, {12.0, tempo_reach(2.0)}), TrainOptions{}, {});
    const Losses without = compute_losses(*model, shard_of(b, {}), TrainOptions{}, {});
    EXPECT_NE(with_warp.rec_motion.item<double>(), without.rec_motion.item<double>());
}

}  // namespace
}  // namespace tv::training
