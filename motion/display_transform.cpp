// display_transform.cpp: TEMOS frame <-> display frame for whole motions.
#include "motion/display_transform.h"

#include <algorithm>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace tv {

glm::vec3 display_head_centre(const glm::vec3& lower_neck, const glm::vec3& upper_neck) {
    const glm::vec3 neck = upper_neck - lower_neck;
    const float length = glm::length(neck);
    const glm::vec3 up = length > 1e-6f ? neck / length : glm::vec3(0.0f, 1.0f, 0.0f);
    return upper_neck + kDisplayHeadRadius * up;
}

glm::vec3 display_head_top(const glm::vec3& lower_neck, const glm::vec3& upper_neck) {
    return display_head_centre(lower_neck, upper_neck) + glm::vec3(0.0f, kDisplayHeadRadius, 0.0f);
}

float motion_min_height(const Motion& motion) {
    if (motion.joints.empty()) return 0.0f;
    float lo = motion.joints[0].y;
    for (const glm::vec3& p : motion.joints) lo = std::min(lo, p.y);
    return lo;
}

std::vector<glm::vec3> motion_to_display(const Motion& motion, const DisplayOptions& options) {
    const float shift = options.floor_at_zero ? motion_min_height(motion) : 0.0f;
    std::vector<glm::vec3> out(motion.joints.size());
    for (size_t i = 0; i < out.size(); ++i) {
        glm::vec3 p = motion.joints[i];
        p.y -= shift;
        out[i] = temos_to_display(p);
    }
    return out;
}

Motion motion_from_display(const std::vector<glm::vec3>& positions, float fps) {
    if (positions.size() % kNumJoints != 0)
        throw std::invalid_argument("motion_from_display: size is not a multiple of 21 joints");
    Motion m = make_motion(static_cast<int>(positions.size() / kNumJoints), fps);
    for (size_t i = 0; i < positions.size(); ++i) m.joints[i] = display_to_temos(positions[i]);
    return m;
}

}  // namespace tv
