// export_frame.h: motions as the glTF and BVH exporters see them.
//
// TEMOS motions live in the mirrored TEMOS frame in MMM units (motion.h). Exported files are in
// the frame every animation tool expects: metres, Y up, the body facing +Z at the first frame with
// its left side at +X, the first frame's root above the origin, the lowest joint on the floor
// y = 0. This header does that once for both exporters (the mirror fix and the 1.7 mm-per-unit scale are the
// display transform of display_transform.h), after validating the input and resampling it to the
// requested output rate.
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "motion/motion.h"

namespace tv {

// A name for messages: the motion's source file, label, or "motion N".
std::string export_motion_name(const Motion& motion, int index);

// Horizontal unit vector the body faces at `frame`, for positions in the display frame (left at
// +X when facing +Z): forward = across x up with across = (LH - RH) + (LS - RS).
glm::vec3 display_facing(const Motion& display_motion, int frame);

// Validates every motion (InputError: empty, NaN, zero-length bones; see rotation_solver.h),
// resamples to fps_out when > 0 (linear; 0 keeps each motion's own rate), converts to the display
// frame and places it as described above. The result's `joints` are display-frame metres.
std::vector<Motion> prepare_motions_for_export(const std::vector<Motion>& motions, double fps_out);

}  // namespace tv
