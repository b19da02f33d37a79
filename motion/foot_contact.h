// foot_contact.h: per-frame foot contact states and the foot-skating ratio of a motion.
//
// Used by the renderer (colouring planted/sliding feet), `--info` (the foot-skating ratio) and the
// evaluation. Works in the TEMOS frame and MMM units (the metrics' convention: 10 units = 1 cm).
//
// The measure (a documented variant of "a foot under 5 cm moving more than 2.5 cm per 1/12.5 s"):
//   - each foot joint has its own rest level: the lowest height it reaches in the motion, above
//     the motion's floor. The MMM joints are inside the foot: a planted toe (LF, RF) sits about 0
//     units above the floor, a planted heel (LMrot, RMrot) about 22;
//   - a joint whose rest level is more than `height` (50 units = 5 cm) above the floor never
//     touches the ground in this motion (e.g. the raised foot of a one-legged stand);
//   - otherwise it is low in a frame when it is within `tolerance` (10 units = 1 cm) of its rest
//     level, and in contact in frame t when it is low in both frames t-1 and t;
//   - in contact, it slides when it travels more than `speed` (25 units = 2.5 cm) on the ground plane
//     per 1/12.5 s (per-frame threshold scaled by the motion's fps: 25 / 8 per 100-Hz frame).
// Why not simply "height < 5 cm": the MMM toes of captured walks pass only 1.3 to 5 cm above the
// floor in mid-swing, fast, so the swing itself counted as skating: 0.69 on the 30 clean Bandai
// Namco walks, 0.81 with the feet really dragged (trajectory stretched x1.3). This rule gives
// 0.043 and 0.225: clean captures barely skate, and dragged feet score five times higher.
//
// Floor: the soft-min floor of the features (tv::soft_min_floor, motion/features.h), one value
// per sequence derived from the lowest heel/toe point; height = y - floor.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "motion/motion.h"

namespace tv {

enum class FootState : uint8_t { kAir, kPlanted, kSliding };

struct FootContactParams {
    float height = 50.0f;     // a joint resting higher than this above the floor never touches it
    float speed = 25.0f;      // MMM units per 1/12.5 s on the ground plane (25 = 2.5 cm)
    float tolerance = 10.0f;  // "low": within this of the joint's rest level (10 = 1 cm)
};

// Per frame, the states of tv::kFootJoints (LMrot, LF, RMrot, RF, in that order):
//   kAir      not in contact: not low in frame t or in frame t-1 (or never touches the ground)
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
