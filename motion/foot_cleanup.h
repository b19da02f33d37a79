// foot_cleanup.h: planted feet locked in place, an option for generated motions that slide their
// feet (`--clean-feet`, the viewport's "Clean feet" toggle). Raw model output stays the default.
//
// Per leg, the contact frames come from the foot-contact detector (motion/foot_contact.h: heel or
// toe low and in contact, planted or sliding). Each run of contact frames is one plant: the foot is
// moved, on the ground plane, so that the midpoint of its heel and toe stays where it is on average
// over the plant; the ankle, heel and toe move together (the foot is carried rigidly) and the knee
// is solved by two-bone IK from the unchanged hip with the frame's own thigh and shank lengths,
// bending in the plane of the original knee. Around each plant the correction fades in and out over
// `blend_seconds` with a smoothstep, so the swing does not jump. A target out of the leg's reach is
// pulled back along the hip-ankle line (the foot then slides by what it could not reach).
// Everything else (root, spine, arms, heights) is left exactly as it was.
#pragma once

#include "motion/foot_contact.h"
#include "motion/motion.h"

namespace tv {

struct FootCleanupParams {
    FootContactParams contact;
    float blend_seconds = 0.16f;  // fade in and out of each plant (2 frames at 12.5 fps)
};

struct FootCleanupReport {
    int plants = 0;               // runs of contact frames, both legs
    int locked_frames = 0;        // (leg, frame) pairs in contact
    double max_shift = 0.0;       // largest ankle correction, MMM units
};

// The motion with its planted feet locked (label and provenance copied; provenance.feet_cleaned set).
Motion clean_feet(const Motion& motion, const FootCleanupParams& params = {}, FootCleanupReport* report = nullptr);

}  // namespace tv
