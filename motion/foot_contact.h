// foot_contact.h: per-frame foot contact states and the foot-skating ratio of a motion.
//
// Used by the renderer (colouring planted/sliding feet), `--info` (the foot-skating ratio) and the
// evaluation. Works in the TEMOS frame and MMM units (the metrics' convention: 10 units = 1 cm).
//
// The measure: a foot joint is in contact in frame t when it is within `height` of the floor in
// both frames t-1 and t (so a foot must stay low across the step, as in the GMD/OmniControl
// skating ratio); it slides when, in contact, it travels more than `speed` units on the ground
// plane per 1/12.5 s (the speed threshold follows the motion's fps: 25 / 8 units per 100-Hz frame).
//
// Documented variant: the height threshold is 20 units (2 cm), not the 50 (5 cm) often quoted.
// The MMM toe joints (LF, RF) of captured walks pass only 1.3 to 5 cm above the floor in mid-swing,
// fast, so with 5 cm the swing phase itself counts as skating: on the 30 Bandai Namco walks,
// 5 cm gives a skating ratio of 0.69 (0.59 with the two-frame rule) for clean captures and 0.81 when the
// feet really slide (trajectory stretched x1.3), while 2 cm with the two-frame rule gives 0.067
// vs 0.262. The MMM heel joints (LMrot, RMrot) sit about 22 units above the sole, so at 2 cm
// they rarely count as low: contact is carried by the toes, and heel strikes (which decelerate
// on the ground in every capture) do not inflate the ratio.
//
// Floor: the soft-min floor of the features (tv::soft_min_floor, temos.md sec. 2 step 1), one value
// per sequence derived from the lowest heel/toe point; height = y - floor.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "motion/motion.h"

namespace tv {

enum class FootState : uint8_t { kAir, kPlanted, kSliding };

struct FootContactParams {
    float height = 20.0f;  // MMM units above the floor (20 = 2 cm; see above for why not 50)
    float speed = 25.0f;   // MMM units per 1/12.5 s on the ground plane (25 = 2.5 cm)
};

// Per frame, the states of tv::kFootJoints (LMrot, LF, RMrot, RF, in that order):
//   kAir      not low: height > params.height in frame t or in frame t-1
//   kPlanted  low, and ground-plane speed <= params.speed
//   kSliding  low, and ground-plane speed >  params.speed
// Frame t compares frames t-1 and t (frame 0 uses frames 0 and 1): speed = |p_t - p_{t-1}| on the
// xz plane, scaled to units per 1/12.5 s by fps / 12.5. A one-frame motion has speed 0 and uses
// its only frame's heights. Empty motion: empty result.
std::vector<std::array<FootState, 4>> foot_states(const Motion& motion, const FootContactParams& params = {});

// Foot-skating ratio in [0, 1]: the fraction of frames in which at least one of the four foot
// joints is kSliding (per foot_states above; denominator: all frames). 0 for an empty motion.
double foot_skating_ratio(const Motion& motion, const FootContactParams& params = {});

}  // namespace tv
