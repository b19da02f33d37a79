// metrics.h: the TEMOS evaluation metrics APE and AVE (the paper's protocol), best/worst/average over
// several samples per text, and a sample-diversity measure.
//
// Used by `temos-viz eval`, the training loop's validation and the GUI's comparison panel.
// Protocol, as the release: ground truth and generated motion each go through the forward feature
// transform (unnormalised, same HeadingMode quirk) and an explicit inverse, then /1000 to metres.
// The pair is compared over the common length (min of the frame counts): both motions are cut to
// it BEFORE the transform, so floors and first-frame canonicalisation see only compared frames (the
// release evaluates each sequence on its own, unpadded). When the two rates differ, the generated
// motion is first resampled linearly to the ground truth's rate (the official protocol upsamples
// the 12.5-fps output x8 to the 100 Hz ground truth, which is the same thing).
// Compared quantities per frame:
//   root   (traj_x, root_y, traj_z)                 traj  (traj_x, traj_z)
//   local  the 20 local joints (features 1..60)     global all 21 joints, canonicalised
// APE = sum over pairs and frames of the L2 distance / total number of frames.
// AVE = per pair, the variance over time of each coordinate (T - 1 denominator); the L2 distance
//       between the two variance vectors; averaged over pairs.
// "mean local" / "mean global" average the per-joint values over the 20 / 21 joints.
#pragma once

#include <array>
#include <utility>
#include <vector>

#include "motion/features.h"
#include "motion/motion.h"

namespace tv {

constexpr double kMetricsUnitsPerMetre = 1000.0;  // the release's /1000

// One set of the four reported columns, in metres.
struct MetricColumns {
    double root = 0.0;         // root joint
    double traj = 0.0;         // global trajectory
    double mean_local = 0.0;   // mean over the 20 local joints
    double mean_global = 0.0;  // mean over the 21 global joints
};

struct MotionMetrics {
    MetricColumns ape;
    MetricColumns ave;
    std::array<double, kNumJoints - 1> ape_local{};  // per local joint (MMM joints 1..20), metres
    std::array<double, kNumJoints> ape_global{};      // per global joint, metres
    std::array<double, kNumJoints - 1> ave_local{};
    std::array<double, kNumJoints> ave_global{};
    int sequences = 0;
    long long frames = 0;  // total compared frames (the APE denominator)
};

struct MetricsOptions {
    HeadingMode heading = HeadingMode::kOfficialKneesElbows;
};

// Metrics over a set of (ground truth, generated) pairs. Pairs whose common length is below 2
// frames cannot define a variance: they throw std::invalid_argument, as does an empty set.
MotionMetrics compute_metrics(const std::vector<std::pair<const Motion*, const Motion*>>& pairs,
                              const MetricsOptions& options = {});
// Convenience for one pair.
MotionMetrics compute_metrics(const Motion& ground_truth, const Motion& generated,
                              const MetricsOptions& options = {});

// Several samples per sequence (Table 2 of the paper). For each sequence, the best and the worst
// sample are chosen by that sequence's root APE; `best` and `worst` are the metrics over the chosen
// pairs, `average` pools every (ground truth, sample) pair (with N samples per sequence this equals
// the mean of the N single-sample evaluations), and `by_index[k]` pools the k-th sample of every
// sequence that has one. Sequences need at least one sample.
struct MultiSampleMetrics {
    MotionMetrics average;
    MotionMetrics best;
    MotionMetrics worst;
    std::vector<MotionMetrics> by_index;
    std::vector<int> best_index;   // per sequence, the chosen sample
    std::vector<int> worst_index;
};
MultiSampleMetrics compute_multi_sample_metrics(const std::vector<const Motion*>& ground_truth,
                                                const std::vector<std::vector<const Motion*>>& samples,
                                                const MetricsOptions& options = {});

// Diversity of N samples of one text: the mean over all N(N-1)/2 pairs of the mean per-joint,
// per-frame L2 distance (metres) between the two canonicalised motions (forward + inverse, so every
// sample starts at the origin with heading 0), over their common length after bringing them to the
// first sample's rate. 0 for fewer than two samples. Higher = more diverse.
double sample_diversity(const std::vector<const Motion*>& samples, const MetricsOptions& options = {});

}  // namespace tv
