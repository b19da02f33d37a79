// foot_contact.cpp: foot heights above the soft-min floor and ground-plane speeds.
#include "motion/foot_contact.h"

#include <algorithm>
#include <cmath>

#include "motion/features.h"

namespace tv {

std::vector<std::array<FootState, 4>> foot_states(const Motion& motion, const FootContactParams& params) {
    const int T = motion.frames();
    std::vector<std::array<FootState, 4>> states(static_cast<size_t>(T));
    if (T == 0) return states;
    const double floor = soft_min_floor(motion);
    // Displacement per frame -> units per 1/12.5 s.
    const double to_speed = static_cast<double>(motion.fps) / static_cast<double>(kTemosFps);
    // Rest level of each foot joint above the floor: its lowest height in the motion.
    std::array<double, 4> rest;
    for (int k = 0; k < 4; ++k) {
        rest[k] = INFINITY;
        for (int t = 0; t < T; ++t) rest[k] = std::min(rest[k], motion.at(t, kFootJoints[k]).y - floor);
    }
    for (int t = 0; t < T; ++t) {
        for (int k = 0; k < 4; ++k) {
            const int j = kFootJoints[k];
            const bool can_touch = rest[k] <= params.height;
            auto low = [&](const glm::vec3& p) { return can_touch && p.y - floor - rest[k] <= params.tolerance; };
            // The pair of frames (a, b) this frame's state is measured on.
            const int a = T == 1 ? 0 : (t == 0 ? 0 : t - 1), b = T == 1 ? 0 : (t == 0 ? 1 : t);
            const glm::vec3 pa = motion.at(a, j), pb = motion.at(b, j);
            if (!low(pa) || !low(pb)) {
                states[t][k] = FootState::kAir;
                continue;
            }
            const glm::vec3 d = pb - pa;
            const double speed = std::sqrt(static_cast<double>(d.x) * d.x + static_cast<double>(d.z) * d.z) * to_speed;
            states[t][k] = speed > params.speed ? FootState::kSliding : FootState::kPlanted;
        }
    }
    return states;
}

double foot_skating_ratio(const Motion& motion, const FootContactParams& params) {
    const auto states = foot_states(motion, params);
    if (states.empty()) return 0.0;
    size_t sliding = 0;
    for (const auto& s : states)
        for (FootState f : s)
            if (f == FootState::kSliding) {
                ++sliding;
                break;
            }
    return static_cast<double>(sliding) / static_cast<double>(states.size());
}

}  // namespace tv
