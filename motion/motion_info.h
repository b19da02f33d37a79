// motion_info.h: the human-readable summary printed by `temos-viz --headless --motion FILE --info`.
//
// One block per motion, aligned "key: value" lines: name and source, frames / fps / duration,
// the source's own length as its header states it (imported files), joints, the bounding box and
// stature at display scale (metres, via motion/display_transform.h), and the foot-skating ratio
// (motion/foot_contact.h).
#pragma once

#include <string>

#include "motion/motion.h"

namespace tv {

// The block of text (ends with a newline).
std::string format_motion_info(const Motion& motion);

// Stature estimate at display scale, in metres: the 80th percentile over frames of the head
// joint's (BUN) height above the motion's floor (tv::soft_min_floor), divided by 0.784, the BUN
// height above the lowest foot joint of the 1000-unit MMM reference body (804 - 20), then scaled
// by kDisplayScale. The percentile keeps crouches and jumps from moving it. 0 for no frames.
double estimate_stature_m(const Motion& motion);

}  // namespace tv
