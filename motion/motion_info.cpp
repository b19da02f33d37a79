// motion_info.cpp: the --info summary (see motion_info.h).
#include "motion/motion_info.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <glm/common.hpp>

#include "motion/display_transform.h"
#include "motion/features.h"
#include "motion/foot_contact.h"
#include "motion/format.h"

namespace tv {
namespace {

constexpr double kMmmBunAboveFootJoints = 784.0;  // MMM reference: BUN 804, lowest foot joint 20
constexpr double kMmmStature = 1000.0;

void line(std::string& out, const char* key, const std::string& value) {
    out += format("  %-14s %s\n", key, value.c_str());
}

}  // namespace

double estimate_stature_m(const Motion& motion) {
    const int T = motion.frames();
    if (T == 0) return 0.0;
    const double floor = soft_min_floor(motion);
    std::vector<double> h(static_cast<size_t>(T));
    for (int t = 0; t < T; ++t) h[static_cast<size_t>(t)] = motion.at(t, kBUN).y - floor;
    const size_t k = std::min(h.size() - 1, static_cast<size_t>(std::floor(0.8 * static_cast<double>(h.size() - 1) + 0.5)));
    std::nth_element(h.begin(), h.begin() + static_cast<long>(k), h.end());
    return h[k] * (kMmmStature / kMmmBunAboveFootJoints) * kDisplayScale;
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
        line(out, "extent:", format("%.3f x %.3f x %.3f m (display frame, 1/640 m per unit)", hi.x - lo.x,
                                    hi.y - lo.y, hi.z - lo.z));
        line(out, "stature:", format("%.2f m (estimated from the head height)", estimate_stature_m(motion)));
        const double skate = foot_skating_ratio(motion);
        line(out, "foot skating:", format("%.3f (%.1f%% of frames with a heel/toe in floor contact sliding over 2.5 cm per 1/12.5 s)",
                                          skate, 100.0 * skate));
    }
    return out;
}

}  // namespace tv
