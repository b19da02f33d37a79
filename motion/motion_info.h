// motion_info.h: the human-readable summary printed by `temos-viz --headless --motion FILE --info`.
//
// One block per motion, aligned "key: value" lines: name and source, frames / fps / duration,
// the source's own length as its header states it (imported files), joints, the bounding box at
// display scale (metres, motion/display_transform.h), the body's height as exported, and the
// foot-skating ratio (motion/foot_contact.h).
#pragma once

#include <string>

#include "motion/motion.h"

namespace tv {

// The block of text (ends with a newline).
std::string format_motion_info(const Motion& motion);

// The height a user measures in Blender or three.js on the exported body, in metres: the top of
// the head ball (display_transform.h) above the floor in the exporters' rest pose (the T-pose of
// motion/rotation_solver.h: legs straight, lowest joint on the floor). It is a property of the
// body, not of a frame: a crouch does not change it. 0 when the motion cannot be exported (no
// frames, NaN, zero-length bones).
double exported_height_m(const Motion& motion);

}  // namespace tv
