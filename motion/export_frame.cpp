// export_frame.cpp: validation, resampling and placement of motions before export.
#include "motion/export_frame.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "motion/display_transform.h"
#include "motion/error.h"
#include "motion/resample.h"
#include "motion/rotation_solver.h"

namespace tv {

std::string export_motion_name(const Motion& motion, int index) {
    if (!motion.provenance.source.empty() && motion.provenance.source != "text" &&
        motion.provenance.source != "interpolation" && motion.provenance.source != "latent")
        return motion.provenance.source;
    if (!motion.label.empty()) return "motion '" + motion.label + "'";
    return "motion " + std::to_string(index);
}

glm::vec3 display_facing(const Motion& m, int frame) {
    const glm::vec3 across = (m.at(frame, kLH) - m.at(frame, kRH)) + (m.at(frame, kLS) - m.at(frame, kRS));
    const glm::vec3 forward(-across.z, 0.0f, across.x);  // across x (0, 1, 0)
    const float len = glm::length(forward);
    return len > 0.0f ? forward / len : glm::vec3(0, 0, 1);
}

std::vector<Motion> prepare_motions_for_export(const std::vector<Motion>& motions, double fps_out) {
    if (motions.empty()) throw InputError("--export: no motion to export");
    std::vector<Motion> out;
    out.reserve(motions.size());
    for (size_t i = 0; i < motions.size(); ++i) {
        const Motion& src = motions[i];
        const std::string name = export_motion_name(src, static_cast<int>(i));
        validate_motion_for_export(src, name);
        Motion m = fps_out > 0.0 && std::fabs(fps_out - src.fps) > 1e-6 ? resample_linear(src, static_cast<float>(fps_out)) : src;
        m.joints = motion_to_display(m, DisplayOptions{true});
        // Turn about the vertical through the first root so the body faces +Z, and move that root
        // above the origin. A rotation about Y keeps the floor at y = 0.
        const glm::vec3 f = display_facing(m, 0);
        const float yaw = std::atan2(f.x, f.z);
        const float c = std::cos(-yaw), s = std::sin(-yaw);
        const glm::vec3 origin(m.at(0, kRoot).x, 0.0f, m.at(0, kRoot).z);
        for (glm::vec3& p : m.joints) {
            const glm::vec3 q = p - origin;
            p = glm::vec3(c * q.x + s * q.z, q.y, -s * q.x + c * q.z);
        }
        // Resampling blends neighbouring frames, which can bring two joints together; check again.
        validate_motion_for_export(m, name);
        out.push_back(std::move(m));
    }
    return out;
}

}  // namespace tv
