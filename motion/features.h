// features.h: the TEMOS "rifke" motion features (64 numbers per frame), forward and inverse.
//
// Used by the model (its input/output space, with the official kit-mmm-xyz statistics), training
// (targets, left/right mirroring for augmentation), the metrics (forward + explicit inverse) and
// the importers/exporters (first-frame canonicalisation). Everything follows
// the TEMOS release's rifke code (Petrovich et al., ECCV 2022), including its quirks, named here:
//   - HeadingMode::kOfficialKneesElbows: the heading is computed from (RK-LK)+(RE-LE), because the
//     release indexes the root-less 20-joint array with 21-joint indices. The official statistics,
//     checkpoint and metrics depend on it, so it is the default.
//   - dtheta (dim 61) is NOT wrapped to (-pi, pi]: +-2pi spikes can occur, the inverse does not care.
//   - the floor is one soft minimum per sequence, not a per-frame minimum.
//
// Layout per frame: [0] root height above the floor; [1..60] joints 1..20 in the local heading
// frame (x', y, z'); [61] heading change since the previous frame (radians per frame); [62,63] root
// velocity on the ground plane in the local heading frame (x', z'), units per frame.
// Features are stored as float32 (what the network consumes); the maths is done in double.
#pragma once

#include <array>
#include <vector>

#include <glm/vec3.hpp>

#include "motion/motion.h"

namespace tv {

constexpr int kNumFeatures = 64;
constexpr int kFeatRootHeight = 0;
constexpr int kFeatLocalJoints = 1;   // first of the 60 local joint coordinates
constexpr int kFeatDTheta = 61;
constexpr int kFeatVelX = 62;
constexpr int kFeatVelZ = 63;

// The first of the three local coordinates (x', y, z') of joint `joint` (1..20; the root has
// none: its height and ground velocity are dims 0 and 61..63).
constexpr int local_feature_dim(int joint) { return kFeatLocalJoints + 3 * (joint - 1); }

enum class HeadingMode {
    kOfficialKneesElbows,  // the release's quirk: (RK-LK)+(RE-LE); faithful default
    kHipsShoulders,        // the intended (RH-LH)+(RS-LS)
};

// T x 64 features, row-major by frame.
struct Features {
    int frames = 0;
    std::vector<float> values;  // frames * kNumFeatures

    float& at(int frame, int dim) { return values[static_cast<size_t>(frame) * kNumFeatures + dim]; }
    float at(int frame, int dim) const { return values[static_cast<size_t>(frame) * kNumFeatures + dim]; }
};

Features make_features(int frames);

// Per-dimension normalisation statistics.
struct FeatureStats {
    std::array<float, kNumFeatures> mean{};
    std::array<float, kNumFeatures> std{};
};

// The official kit-mmm-xyz statistics (kit-mmm-xyz-jfeats_{mean,std}.pt), as float32 constants.
const FeatureStats& official_kit_stats();

// Statistics of a set of feature sequences, all frames pooled: mean and unbiased std (N - 1
// denominator, torch.std's default, as the release computed its files). Computed in double.
// Throws std::invalid_argument when there are fewer than two frames in total.
FeatureStats compute_feature_stats(const std::vector<Features>& sequences);

// The per-sequence floor of section 2, step 1: with h_t = min over the feet {14,15,19,20} of y,
// floor = min(h) - log(0.5 + exp(min(h) - max(h))), exactly as the release: about min(h) + ln 2
// (0.69 units above the lowest foot point) when the feet move a lot, min(h) - ln 1.5 when they stay
// at one height. Returns 0 for an empty motion.
double soft_min_floor(const Motion& motion);

// Heading angle theta_t = atan2(-across_z, across_x) of one frame (radians), for the given mode.
double heading_angle(const Motion& motion, int frame, HeadingMode mode = HeadingMode::kOfficialKneesElbows);

// Forward transform (joints -> unnormalised features), section 2 steps 1-7. The velocities and
// dtheta are per frame of the motion's own rate (the network expects 12.5 fps input).
Features motion_to_features(const Motion& motion, HeadingMode mode = HeadingMode::kOfficialKneesElbows);

// Inverse transform (unnormalised features -> joints), section 2 inverse steps 2-5. The result
// starts at the origin with heading 0 (dtheta of frame 0 is ignored, as in the release), its
// floor is the one implied by dim 0 (near y = 0). `fps` is stored in the returned motion.
Motion features_to_motion(const Features& features, float fps = kTemosFps);

// (f - mean) / (std + 1e-12), and back: f * std + mean (the release's exact formulas).
void normalise_features(Features& features, const FeatureStats& stats = official_kit_stats());
void unnormalise_features(Features& features, const FeatureStats& stats = official_kit_stats());

// joints -> features -> joints: the first frame's root at the ground-plane origin, heading 0,
// floor at about y = 0 (the soft-min floor subtracted). What the metrics and model compare.
Motion canonicalise_motion(const Motion& motion, HeadingMode mode = HeadingMode::kOfficialKneesElbows);

// Double-precision variants (what canonicalise_motion and the metrics use, so that no float32
// rounding of the features enters a round trip): values are frames x 64, unnormalised.
std::vector<double> motion_to_features_f64(const Motion& motion, HeadingMode mode = HeadingMode::kOfficialKneesElbows);
// Inverse of unnormalised double features: frames x 21 positions (TEMOS frame, MMM units).
std::vector<glm::dvec3> features_to_joints_f64(const double* values, int frames);

// Left/right mirror for training augmentation: x -> -x and every joint swapped with its
// counterpart (tv::joint_mirror), so the result is again a plausible body (left on the left).
Motion mirror_motion(const Motion& motion);

}  // namespace tv
