// display_transform.h: the one conversion between the TEMOS frame and the display/world frame.
//
// The TEMOS frame (motion.h) is a mirror image of the world in MMM units. Viewing and exporting
// need a right-handed, Y-up frame in metres; this header is the ONLY place that conversion lives,
// used by the renderer's input and the glTF/BVH exporters (and the importers going back):
//   display = (-x, y, z) * kDisplayScale
// The x -> -x flip undoes the mirror (the body keeps facing +Z, its right side moves to -X as in
// any right-handed Y-up viewer).
//
// The scale: MMM data are normalised to the performer's size (a "1000-unit" body; the reference
// model's head segment, kMmmHeadLength, ends 130 units above BUN). Nothing records that size, so
// temos-viz shows and exports every body at one adult scale, 1.8 mm per unit: imported clips and
// generated motions measure 940-960 units from the floor to the top of the head in the rest pose,
// 1.69-1.73 m (tests/app/cli_info_test.cpp). (The official renderer's 1/640 m made them 1.5 m
// tall, the head ball at chin height.) The metrics
// keep the paper's metres, units / 1000 (motion/metrics.h).
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "motion/motion.h"

namespace tv {

constexpr float kDisplayScale = 1.8e-3f;  // metres per MMM unit on screen and in exports

// The head ball of the renderer and the exporters: its diameter is the MMM head length, it sits on
// the upper neck (BUN) and points along the neck (BLN -> BUN).
constexpr float kDisplayHeadRadius = 0.5f * kMmmHeadLength * kDisplayScale;
// Its centre for neck joints in the display frame (straight up when the neck has no length).
glm::vec3 display_head_centre(const glm::vec3& lower_neck, const glm::vec3& upper_neck);
// Its highest point: what a camera must keep in view and what a user measures a body's height to.
glm::vec3 display_head_top(const glm::vec3& lower_neck, const glm::vec3& upper_neck);

inline glm::vec3 temos_to_display(const glm::vec3& p) {
    return glm::vec3(-p.x * kDisplayScale, p.y * kDisplayScale, p.z * kDisplayScale);
}
inline glm::vec3 display_to_temos(const glm::vec3& p) {
    return glm::vec3(-p.x / kDisplayScale, p.y / kDisplayScale, p.z / kDisplayScale);
}

struct DisplayOptions {
    // Shift vertically so the motion's lowest joint over all frames is at y = 0 (feet on the grid).
    bool floor_at_zero = false;
};

// Lowest y over all joints and frames, in TEMOS units (0 for an empty motion). floor_at_zero
// subtracts exactly this, so nothing goes below the ground plane.
float motion_min_height(const Motion& motion);

// All joint positions of a motion in the display frame (metres), frames x 21, row-major by frame.
std::vector<glm::vec3> motion_to_display(const Motion& motion, const DisplayOptions& options = {});

// Back to the TEMOS frame: `positions` is frames x 21 in display metres. Throws
// std::invalid_argument when the size is not a multiple of 21.
Motion motion_from_display(const std::vector<glm::vec3>& positions, float fps);

}  // namespace tv
