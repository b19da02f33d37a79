// synthetic_motion.h: a procedural walker on the MMM skeleton, in the TEMOS frame.
//
// For what must not depend on third-party data: the golden-image tests (goldens are committed, the
// Bandai/KIT data never is), the render benchmark and demos. A plausible gait (hip/knee/ankle swing,
// arm counter-swing, pelvis bob) walked along a gentle arc, so every renderer feature shows: all
// five chains, a curved trajectory, planted and sliding feet. Deterministic.
#pragma once

#include "motion/motion.h"

namespace tv {

struct SyntheticWalkParams {
    int frames = 40;
    float fps = kTemosFps;
    float speed = 900.0f;         // MMM units per second (~1.4 m/s at the display scale)
    float turn_rate = 0.25f;      // radians per second around +Y (0: straight line along +Z)
    float heading = 0.0f;         // initial heading in radians (0: walking along +Z)
    float phase = 0.0f;           // gait phase offset in radians
    float step_period = 1.1f;     // seconds per gait cycle (two steps)
    float arm_swing_deg = 22.0f;
};

// The motion, label "synthetic_walk". Throws std::invalid_argument when frames < 1 or fps <= 0.
Motion make_synthetic_walk(const SyntheticWalkParams& params = {});

}  // namespace tv
