// foot_cleanup.cpp: locks planted feet with two-bone IK (see foot_cleanup.h).
#include "motion/foot_cleanup.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

namespace tv {
namespace {

struct Leg {
    int hip, knee, ankle, heel, toe;
    int heel_state, toe_state;  // indices into foot_states' four columns
};
constexpr Leg kLegs[] = {{kLH, kLK, kLA, kLMrot, kLF, 0, 1}, {kRH, kRK, kRA, kRMrot, kRF, 2, 3}};

glm::dvec2 ground(const glm::vec3& p) { return {p.x, p.z}; }

double smoothstep(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3.0 - 2.0 * x);
}

// Which joints of a leg touch the ground in each frame.
struct LegContact {
    std::vector<bool> heel, toe;
    bool any(int t) const { return heel[t] || toe[t]; }
};

// The ground-plane correction of one leg per frame. Within a plant, each frame cancels the step
// that the joint in contact made since the previous frame (the toe while it is down in both frames,
// else the heel: a step rolls from heel to toe, so pinning one point would drag the other), so the
// planted joint does not move at all; the correction is then centred on the plant (the foot is held
// where it was on average) and fades out over `blend` frames on each side.
std::vector<glm::dvec2> leg_offsets(const Motion& m, const Leg& leg, const LegContact& contact, int blend,
                                    FootCleanupReport& report) {
    const int T = m.frames();
    std::vector<glm::dvec2> offset(static_cast<size_t>(T), glm::dvec2(0.0));
    std::vector<double> weight(static_cast<size_t>(T), 0.0);
    for (int a = 0; a < T;) {
        if (!contact.any(a)) {
            ++a;
            continue;
        }
        int b = a;
        while (b + 1 < T && contact.any(b + 1)) ++b;
        glm::dvec2 mean(0.0);
        for (int t = a + 1; t <= b; ++t) {
            const int joint = contact.toe[t] && contact.toe[t - 1] ? leg.toe : leg.heel;
            offset[t] = offset[t - 1] - (ground(m.at(t, joint)) - ground(m.at(t - 1, joint)));
            mean += offset[t];
        }
        mean /= static_cast<double>(b - a + 1);
        for (int t = a; t <= b; ++t) {
            offset[t] -= mean;
            weight[t] = 1.0;
        }
        // Fade the end corrections out into the neighbouring swing frames; the heavier wins.
        for (int k = 1; k <= blend; ++k) {
            const double w = smoothstep(1.0 - static_cast<double>(k) / (blend + 1));
            for (const auto& [t, from] : {std::pair{a - k, a}, std::pair{b + k, b}}) {
                if (t < 0 || t >= T || contact.any(t) || w <= weight[t]) continue;
                offset[t] = w * offset[from];
                weight[t] = w;
            }
        }
        report.plants += 1;
        report.locked_frames += b - a + 1;
        a = b + 1;
    }
    return offset;
}

// Knee for a hip, an ankle target and the two bone lengths, bending towards `pole`.
glm::dvec3 solve_knee(const glm::dvec3& hip, glm::dvec3& ankle, double thigh, double shank, const glm::dvec3& pole) {
    glm::dvec3 axis = ankle - hip;
    double d = glm::length(axis);
    if (d < 1e-9) return pole;
    axis /= d;
    const double reach = 0.999 * (thigh + shank), fold = std::abs(thigh - shank) * 1.001 + 1e-6;
    if (d > reach || d < fold) {
        d = std::clamp(d, fold, reach);
        ankle = hip + axis * d;
    }
    const double along = (thigh * thigh - shank * shank + d * d) / (2.0 * d);
    const double radius = std::sqrt(std::max(thigh * thigh - along * along, 0.0));
    glm::dvec3 bend = pole - hip;
    bend -= glm::dot(bend, axis) * axis;
    const double n = glm::length(bend);
    if (n < 1e-9) {
        // Straight leg in the original: bend forward (+Z in the body's frame is not known here;
        // any perpendicular keeps the lengths).
        bend = glm::cross(axis, std::abs(axis.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0));
    }
    return hip + along * axis + radius * glm::normalize(bend);
}

}  // namespace

Motion clean_feet(const Motion& motion, const FootCleanupParams& params, FootCleanupReport* report_out) {
    Motion out = motion;
    out.provenance.feet_cleaned = true;
    FootCleanupReport report;
    const int T = motion.frames();
    if (T == 0) {
        if (report_out) *report_out = report;
        return out;
    }
    const auto states = foot_states(motion, params.contact);
    const int blend = std::max(0, static_cast<int>(std::lround(params.blend_seconds * motion.fps)));
    for (const Leg& leg : kLegs) {
        LegContact contact{std::vector<bool>(static_cast<size_t>(T)), std::vector<bool>(static_cast<size_t>(T))};
        for (int t = 0; t < T; ++t) {
            contact.heel[t] = states[t][leg.heel_state] != FootState::kAir;
            contact.toe[t] = states[t][leg.toe_state] != FootState::kAir;
        }
        const std::vector<glm::dvec2> offset = leg_offsets(motion, leg, contact, blend, report);
        for (int t = 0; t < T; ++t) {
            if (offset[t] == glm::dvec2(0.0)) continue;
            const glm::dvec3 hip(motion.at(t, leg.hip)), knee(motion.at(t, leg.knee)), ankle(motion.at(t, leg.ankle));
            glm::dvec3 target = ankle + glm::dvec3(offset[t].x, 0.0, offset[t].y);
            const glm::dvec3 new_knee =
                solve_knee(hip, target, glm::length(knee - hip), glm::length(ankle - knee), knee);
            const glm::dvec3 shift = target - ankle;
            report.max_shift = std::max(report.max_shift, glm::length(shift));
            out.at(t, leg.knee) = glm::vec3(new_knee);
            out.at(t, leg.ankle) = glm::vec3(target);
            out.at(t, leg.heel) = glm::vec3(glm::dvec3(motion.at(t, leg.heel)) + shift);
            out.at(t, leg.toe) = glm::vec3(glm::dvec3(motion.at(t, leg.toe)) + shift);
        }
    }
    if (report_out) *report_out = report;
    return out;
}

}  // namespace tv
