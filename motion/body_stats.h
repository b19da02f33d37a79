// body_stats.h: how much a body moves its limbs and how it stands, the measures that show a
// generated motion that glides along its path with its limbs still (torch-free).
//
// Used by `temos-viz eval` (per content, generated against real), the training loop's validation
// (train/train.cpp) and the overfit test. All in the TEMOS frame (MMM units, Y up).
//   limb speed     mean speed, units per second, of the wrists and ankles relative to the root
//                  joint: |(p_j(t+1) - p_root(t+1)) - (p_j(t) - p_root(t))| * fps averaged over
//                  the four joints and the T-1 frame steps. A body that walks steps (real Bandai
//                  walks 395-884 units/s); one that glides keeps it near 0 while its root travels.
//   knee flexion   mean over frames and both legs of the angle, degrees, between the thigh
//                  (hip -> knee) and the shank (knee -> ankle): 0 for a straight leg.
//   pelvis height  median over frames of the root joint's height above the floor (the soft minimum
//                  of the foot joints, as the feature transform measures it).
//   root speed     mean speed, units per second, of the root joint across the floor (x and z): how
//                  fast the body travels, whatever its limbs do (real Bandai walks 600-750).
#pragma once

#include <array>

#include "motion/motion.h"

namespace tv {

// The joints whose speed is the limb speed: the wrists and the ankles.
constexpr std::array<int, 4> kLimbEndJoints = {kLW, kRW, kLA, kRA};

struct BodyStats {
    double limb_speed = 0;       // units / s
    double knee_flexion_deg = 0; // degrees
    double pelvis_height = 0;    // units
    double root_speed = 0;       // units / s, across the floor
};

// The four measures of one motion (at its own fps). Needs at least 2 frames for the speed
// (0 otherwise).
BodyStats body_stats(const Motion& motion);

}  // namespace tv
