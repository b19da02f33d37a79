// body_stats.cpp: limb speed, knee flexion and pelvis height of a motion (see body_stats.h).
#include "motion/body_stats.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "motion/features.h"

namespace tv {
namespace {

double limb_speed(const Motion& m) {
    const int T = m.frames();
    if (T < 2) return 0.0;
    double sum = 0.0;
    for (int t = 0; t + 1 < T; ++t)
        for (int j : kLimbEndJoints) {
            const glm::dvec3 a = glm::dvec3(m.at(t, j)) - glm::dvec3(m.at(t, kRoot));
            const glm::dvec3 b = glm::dvec3(m.at(t + 1, j)) - glm::dvec3(m.at(t + 1, kRoot));
            sum += glm::length(b - a);
        }
    return sum / ((T - 1) * static_cast<double>(kLimbEndJoints.size())) * m.fps;
}

double root_speed(const Motion& m) {
    const int T = m.frames();
    if (T < 2) return 0.0;
    double sum = 0.0;
    for (int t = 0; t + 1 < T; ++t) {
        const glm::dvec3 step = glm::dvec3(m.at(t + 1, kRoot)) - glm::dvec3(m.at(t, kRoot));
        sum += std::hypot(step.x, step.z);
    }
    return sum / (T - 1) * m.fps;
}

double flexion_deg(const glm::dvec3& hip, const glm::dvec3& knee, const glm::dvec3& ankle) {
    const glm::dvec3 thigh = knee - hip, shank = ankle - knee;
    const double n = glm::length(thigh) * glm::length(shank);
    if (n <= 0.0) return 0.0;
    const double c = std::clamp(glm::dot(thigh, shank) / n, -1.0, 1.0);
    return std::acos(c) * 180.0 / M_PI;
}

}  // namespace

BodyStats body_stats(const Motion& m) {
    BodyStats s;
    const int T = m.frames();
    if (T == 0) return s;
    s.limb_speed = limb_speed(m);
    s.root_speed = root_speed(m);
    double knees = 0.0;
    std::vector<double> heights(static_cast<size_t>(T));
    const double floor = soft_min_floor(m);
    for (int t = 0; t < T; ++t) {
        knees += flexion_deg(m.at(t, kLH), m.at(t, kLK), m.at(t, kLA));
        knees += flexion_deg(m.at(t, kRH), m.at(t, kRK), m.at(t, kRA));
        heights[static_cast<size_t>(t)] = m.at(t, kRoot).y - floor;
    }
    s.knee_flexion_deg = knees / (2.0 * T);
    std::nth_element(heights.begin(), heights.begin() + T / 2, heights.end());
    s.pelvis_height = heights[static_cast<size_t>(T / 2)];
    return s;
}

}  // namespace tv
