// motion_info.cpp: the --info summary (see motion_info.h).
#include "motion/motion_info.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <glm/common.hpp>

#include "motion/display_transform.h"
#include "motion/error.h"
#include "motion/export_frame.h"
#include "motion/foot_contact.h"
#include "motion/format.h"
#include "motion/rotation_solver.h"

namespace tv {
namespace {

void line(std::string& out, const char* key, const std::string& value) {
    out += format("  %-14s %s\n", key, value.c_str());
}

}  // namespace

double exported_height_m(const Motion& motion) {
    try {
        // The exporters' own preparation and rest skeleton, so the figure is the exported body's.
        const std::vector<Motion> prepared = prepare_motions_for_export({motion}, 0.0);
        const RestSkeleton rest = build_rest_skeleton({&prepared[0]});
        return display_head_top(rest.world[kBLN], rest.world[kBUN]).y;
    } catch (const InputError&) {
        return 0.0;
    }
}

std::string format_motion_info(const Motion& motion) {
    std::string out = format("%s\n", motion.label.empty() ? "(unnamed motion)" : motion.label.c_str());
    const MotionProvenance& p = motion.provenance;
    if (!p.source.empty()) line(out, "source:", p.source);
    if (!p.text.empty()) line(out, "text:", "\"" + p.text + "\"");
    if (p.seed >= 0) line(out, "seed:", format("%lld (sample %d, fact %.3g)", p.seed, p.sample_index, p.fact));
    if (p.source_fps > 0.0 && p.source_frames > 0)
        line(out, "source frames:", format("%lld at %.4g fps = %.3f s", p.source_frames, p.source_fps,
                                           static_cast<double>(p.source_frames) / p.source_fps));
    const int T = motion.frames();
    line(out, "frames:", format("%d at %.4g fps", T, motion.fps));
    line(out, "duration:", format("%.3f s (first to last frame)", motion.duration_seconds()));
    line(out, "joints:", format("%d (MMM skeleton)", kNumJoints));
    if (T > 0) {
        const std::vector<glm::vec3> d = motion_to_display(motion);
        glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
        for (const glm::vec3& q : d) {
            lo = glm::min(lo, q);
            hi = glm::max(hi, q);
        }
        lo += glm::vec3(0.0f);  // -0 -> +0, so an edge on an axis prints as +0.000
        hi += glm::vec3(0.0f);
        line(out, "bounding box:", format("x %+.3f .. %+.3f  y %+.3f .. %+.3f  z %+.3f .. %+.3f m", lo.x, hi.x, lo.y,
                                          hi.y, lo.z, hi.z));
        line(out, "extent:", format("%.3f x %.3f x %.3f m (joints, display frame, %.1f mm per unit)", hi.x - lo.x,
                                    hi.y - lo.y, hi.z - lo.z, 1000.0 * kDisplayScale));
        const double height = exported_height_m(motion);
        if (height > 0.0) line(out, "height:", format("%.2f m (floor to the top of the head in the exports' rest pose)", height));
        const double skate = foot_skating_ratio(motion);
        line(out, "foot skating:", format("%.3f (%.1f%% of frames with a heel/toe in floor contact sliding over 2.5 cm per 1/12.5 s)",
                                          skate, 100.0 * skate));
    }
    return out;
}

}  // namespace tv
