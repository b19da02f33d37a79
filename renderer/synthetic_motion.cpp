// synthetic_motion.cpp: see synthetic_motion.h.
#include "renderer/synthetic_motion.h"

#include <cmath>
#include <stdexcept>

namespace tv {
namespace {

constexpr float kPi = 3.14159265358979f;
float rad(float deg) { return deg * kPi / 180.0f; }

// A direction in the sagittal (y, z) plane, `angle` radians forward of straight down.
glm::vec3 down_forward(float angle) { return glm::vec3(0.0f, -std::cos(angle), std::sin(angle)); }

}  // namespace

Motion make_synthetic_walk(const SyntheticWalkParams& p) {
    if (p.frames < 1 || !(p.fps > 0.0f)) throw std::invalid_argument("make_synthetic_walk: need frames >= 1 and fps > 0");
    Motion m = make_motion(p.frames, p.fps);
    m.label = "synthetic_walk";
    m.provenance.source = "synthetic";
    // Body measures in MMM units (normalised body about 1000 units tall, root height ~540 at rest
    // with the knees slightly bent). TEMOS frame: faces +Z, the RIGHT side at +X (a mirror image).
    const float thigh = 250.0f, shank = 245.0f, upper_arm = 165.0f, forearm = 150.0f;
    const float hip_half = 62.0f, shoulder_half = 110.0f;
    glm::vec3 position(0.0f);
    float heading = p.heading;
    for (int f = 0; f < p.frames; ++f) {
        const float t = f / p.fps;
        const float phi = 2.0f * kPi * t / p.step_period + p.phase;
        const float bob = 12.0f * std::cos(2.0f * phi);
        glm::vec3 local[kNumJoints];
        const glm::vec3 root(0.0f, 530.0f + bob, 0.0f);
        local[kRoot] = root;
        local[kBP] = root + glm::vec3(0, 75, -5);
        local[kBT] = local[kBP] + glm::vec3(0, 140, -8);
        local[kBLN] = local[kBT] + glm::vec3(0, 150, 12);
        local[kBUN] = local[kBLN] + glm::vec3(0, 110, 18);
        // Legs: side = +1 right (+X), -1 left; the two legs half a cycle apart.
        for (int side = -1; side <= 1; side += 2) {
            const float ph = side > 0 ? phi : phi + kPi;
            const float hip_angle = rad(24.0f) * std::sin(ph);
            // Knee bends during swing (when the leg comes forward) and a little at heel strike.
            const float knee = rad(8.0f) + rad(50.0f) * std::max(0.0f, std::sin(ph + 1.2f));
            const float ankle_pitch = rad(12.0f) * std::sin(ph - 0.6f);
            const glm::vec3 hip = root + glm::vec3(side * hip_half, -15.0f, 0.0f);
            const glm::vec3 knee_p = hip + thigh * down_forward(hip_angle);
            const glm::vec3 ankle = knee_p + shank * down_forward(hip_angle - knee);
            const glm::vec3 foot_dir(0.0f, std::sin(ankle_pitch), std::cos(ankle_pitch));
            const glm::vec3 heel = ankle + glm::vec3(0, -35, 0) - 30.0f * foot_dir;
            const glm::vec3 toe = ankle + glm::vec3(0, -40, 0) + 140.0f * foot_dir;
            const int h = side > 0 ? kRH : kLH, k = side > 0 ? kRK : kLK, a = side > 0 ? kRA : kLA;
            const int hl = side > 0 ? kRMrot : kLMrot, to = side > 0 ? kRF : kLF;
            local[h] = hip;
            local[k] = knee_p;
            local[a] = ankle;
            local[hl] = heel;
            local[to] = toe;
            // Arms swing against the leg of the same side.
            const float swing = -rad(p.arm_swing_deg) * std::sin(ph);
            const glm::vec3 shoulder = local[kBLN] + glm::vec3(side * shoulder_half, -25.0f, -5.0f);
            const glm::vec3 elbow = shoulder + upper_arm * down_forward(swing) + glm::vec3(side * 12.0f, 0, 0);
            const glm::vec3 wrist = elbow + forearm * down_forward(swing + rad(25.0f)) + glm::vec3(side * 6.0f, 0, 0);
            local[side > 0 ? kRS : kLS] = shoulder;
            local[side > 0 ? kRE : kLE] = elbow;
            local[side > 0 ? kRW : kLW] = wrist;
        }
        // Place the local pose on the path: rotate about +Y by the heading, then translate.
        const float c = std::cos(heading), s = std::sin(heading);
        for (int j = 0; j < kNumJoints; ++j) {
            const glm::vec3 q = local[j];
            m.at(f, j) = glm::vec3(c * q.x + s * q.z, q.y, -s * q.x + c * q.z) + position;
        }
        position += glm::vec3(std::sin(heading), 0.0f, std::cos(heading)) * (p.speed / p.fps);
        heading += p.turn_rate / p.fps;
    }
    return m;
}

}  // namespace tv
