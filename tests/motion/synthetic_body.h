// synthetic_body.h: synthetic MMM motions with known rotations, shared by the export tests.
//
// A hand-built skeleton of a ~1.7 m body in the display frame (metres, Y up, facing +Z, left at
// +X) is posed by forward kinematics from explicit local rotations; `to_temos` then converts the
// result into the TEMOS frame (mirrored, MMM units), which is what exporters receive.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "motion/display_transform.h"
#include "motion/motion.h"
#include "motion/rotation_solver.h"

namespace tv::test {

inline std::array<glm::vec3, kNumJoints> body_offsets() {
    std::array<glm::vec3, kNumJoints> o{};
    o[kRoot] = {0, 0.95f, 0};
    o[kBP] = {0, 0.10f, 0};
    o[kBT] = {0, 0.16f, 0};
    o[kBLN] = {0, 0.22f, 0};
    o[kBUN] = {0, 0.14f, 0};
    o[kLS] = {0.16f, -0.03f, 0.01f};
    o[kLE] = {0.28f, 0, 0};
    o[kLW] = {0.25f, 0, 0};
    o[kRS] = {-0.16f, -0.03f, 0.01f};
    o[kRE] = {-0.28f, 0, 0};
    o[kRW] = {-0.25f, 0, 0};
    o[kLH] = {0.09f, -0.08f, 0.0f};
    o[kLK] = {0, -0.42f, 0};
    o[kLA] = {0, -0.40f, 0};
    o[kLMrot] = {0, -0.05f, 0};
    o[kLF] = {0, 0, 0.16f};
    o[kRH] = {-0.09f, -0.08f, 0.0f};
    o[kRK] = {0, -0.42f, 0};
    o[kRA] = {0, -0.40f, 0};
    o[kRMrot] = {0, -0.05f, 0};
    o[kRF] = {0, 0, 0.16f};
    return o;
}

inline RestSkeleton body_skeleton() {
    RestSkeleton r;
    r.offsets = body_offsets();
    for (int j = 0; j < kNumJoints; ++j)
        r.world[j] = joint_parent(j) < 0 ? r.offsets[j] : r.world[joint_parent(j)] + r.offsets[j];
    return r;
}

// Display-frame positions -> a Motion in the TEMOS frame.
inline Motion to_temos(const Motion& display) {
    Motion m = display;
    for (glm::vec3& p : m.joints) p = display_to_temos(p);
    return m;
}

// A walk of `frames` frames at `fps` in the display frame: the root moves forward along the
// heading (which turns by `turn` radians over the clip), legs and arms swing, knees and elbows bend.
inline Motion synthetic_walk_display(int frames, float fps = 12.5f, float turn = 0.6f) {
    const RestSkeleton body = body_skeleton();
    Motion m = make_motion(frames, fps);
    glm::vec3 root(0.0f, 0.93f, 0.0f);
    std::array<glm::quat, kNumJoints> q;
    for (int t = 0; t < frames; ++t) {
        const float time = t / fps;
        const float phase = 2.0f * 3.14159265f * 0.9f * time;
        const float yaw = turn * t / std::max(1, frames - 1);
        q.fill(glm::quat(1, 0, 0, 0));
        q[kRoot] = glm::angleAxis(yaw, glm::vec3(0, 1, 0)) * glm::angleAxis(0.05f * std::sin(2 * phase), glm::vec3(0, 0, 1));
        q[kBT] = glm::angleAxis(0.1f * std::sin(phase), glm::vec3(0, 1, 0));
        q[kLH] = glm::angleAxis(-0.45f * std::sin(phase), glm::vec3(1, 0, 0));
        q[kRH] = glm::angleAxis(0.45f * std::sin(phase), glm::vec3(1, 0, 0));
        q[kLK] = glm::angleAxis(0.1f + 0.5f * std::max(0.0f, std::sin(phase + 1.2f)), glm::vec3(1, 0, 0));
        q[kRK] = glm::angleAxis(0.1f + 0.5f * std::max(0.0f, -std::sin(phase + 1.2f)), glm::vec3(1, 0, 0));
        q[kLA] = glm::angleAxis(0.15f * std::sin(phase), glm::vec3(1, 0, 0));
        q[kRA] = glm::angleAxis(-0.15f * std::sin(phase), glm::vec3(1, 0, 0));
        // Arms down by the sides (from the T-pose), swinging opposite to the legs, elbows bent.
        q[kLS] = glm::angleAxis(0.4f * std::sin(phase), glm::vec3(1, 0, 0)) * glm::angleAxis(-1.3f, glm::vec3(0, 0, 1));
        q[kRS] = glm::angleAxis(-0.4f * std::sin(phase), glm::vec3(1, 0, 0)) * glm::angleAxis(1.3f, glm::vec3(0, 0, 1));
        q[kLE] = glm::angleAxis(0.5f + 0.2f * std::sin(phase), glm::vec3(0, -1, 0));
        q[kRE] = glm::angleAxis(0.5f - 0.2f * std::sin(phase), glm::vec3(0, 1, 0));
        forward_kinematics_frame(body, root, q.data(), nullptr, &m.joints[static_cast<size_t>(t) * kNumJoints]);
        root += glm::angleAxis(yaw, glm::vec3(0, 1, 0)) * glm::vec3(0, 0, 1.2f / fps);
    }
    m.label = "synthetic walk";
    return m;
}

inline Motion synthetic_walk(int frames, float fps = 12.5f, float turn = 0.6f) {
    Motion m = to_temos(synthetic_walk_display(frames, fps, turn));
    m.provenance.source = "text";
    m.provenance.text = "a person walks forward and turns slightly";
    m.provenance.seed = 3;
    m.provenance.fact = 1.0f;
    return m;
}

}  // namespace tv::test
