// foot_contact.h: per-frame foot contact states and the foot-skating ratio of a motion.
//
// Used by the renderer (colouring planted/sliding feet), `--info` (the foot-skating ratio) and the
// evaluation. Works in the TEMOS frame and MMM units. The thresholds are the usual ones of the
// literature expressed in MMM units with the metrics' /1000 convention: a foot joint is "low" when it
// is at most 50 units (5 cm) above the floor, and "moving" when it travels more than 25 units
// (2.5 cm) on the ground plane per 1/12.5 s; the speed threshold is scaled to the motion's fps, so
// a 100-fps motion uses 25 / 8 units per frame.
//
// Floor: the soft-min floor of the features (tv::soft_min_floor, temos.md sec. 2 step 1), i.e. one
// value per sequence derived from the lowest heel/toe point; height = y - floor.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "motion/motion.h"

namespace tv {

enum class FootState : uint8_t { kAir, kPlanted, kSliding };

struct FootContactParams {
    float height = 50.0f;  // MMM units above the floor (50 = 5 cm)
    float speed = 25.0f;   // MMM units per 1/12.5 s on the ground plane (25 = 2.5 cm)
};

// Per frame, the states of tv::kFootJoints (LMrot, LF, RMrot, RF, in that order):
//   kAir      height > params.height
//   kPlanted  low, and ground-plane speed <= params.speed
//   kSliding  low, and ground-plane speed >  params.speed
// The speed of frame t is |p_t - p_{t-1}| on the xz plane (frame 0 uses frames 0 -> 1), scaled to
// units per 1/12.5 s by fps / 12.5. A one-frame motion has speed 0. Empty motion: empty result.
std::vector<std::array<FootState, 4>> foot_states(const Motion& motion, const FootContactParams& params = {});

// Foot-skating ratio in [0, 1]: the fraction of frames in which at least one of the four foot
// joints is kSliding (per foot_states above; denominator: all frames). 0 for an empty motion.
double foot_skating_ratio(const Motion& motion, const FootContactParams& params = {});

}  // namespace tv
