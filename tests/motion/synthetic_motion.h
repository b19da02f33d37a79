// synthetic_motion.h: hand-made MMM motions with known features, shared by the motion tests.
//
// The body is the official kit-mmm-xyz mean pose (the feature means, dims 1..60) made exactly
// left/right symmetric, so its across-vector is +X in both heading modes and its heading is 0.
// A motion is built from a per-frame root position and yaw; yaw uses the rotation that the
// feature transform measures as +theta: x' = x cos a + z sin a, z' = -x sin a + z cos a.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <random>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "motion/features.h"
#include "motion/motion.h"

namespace tv::test {

using Pose = std::array<glm::vec3, kNumJoints>;  // root-relative x/z, absolute y

inline Pose symmetric_mean_pose() {
    const FeatureStats& st = official_kit_stats();
    Pose p;
    p[kRoot] = glm::vec3(0.0f, st.mean[0], 0.0f);
    for (int j = 1; j < kNumJoints; ++j)
        p[j] = glm::vec3(st.mean[1 + 3 * (j - 1)], st.mean[2 + 3 * (j - 1)], st.mean[3 + 3 * (j - 1)]);
    // Centre line on x = 0, right side = mirror of the left side.
    for (int j = 0; j < kNumJoints; ++j) {
        if (joint_side(j) == Side::Center) p[j].x = 0.0f;
        if (joint_side(j) == Side::Right) {
            const glm::vec3 l = p[joint_mirror(j)];
            p[j] = glm::vec3(-l.x, l.y, l.z);
        }
    }
    return p;
}

inline glm::vec3 yaw_rotate(const glm::vec3& v, double a) {
    const double c = std::cos(a), s = std::sin(a);
    return glm::vec3(static_cast<float>(v.x * c + v.z * s), v.y, static_cast<float>(-v.x * s + v.z * c));
}

// frame(t, pose, root_xz, yaw): fills the pose (root-relative), the root ground position and yaw.
inline Motion build_motion(int frames, float fps,
                           const std::function<void(int, Pose&, glm::vec2&, double&)>& frame) {
    Motion m = make_motion(frames, fps);
    for (int t = 0; t < frames; ++t) {
        Pose pose = symmetric_mean_pose();
        glm::vec2 root(0.0f);
        double yaw = 0.0;
        frame(t, pose, root, yaw);
        for (int j = 0; j < kNumJoints; ++j) {
            glm::vec3 p = yaw_rotate(pose[j], yaw);
            m.at(t, j) = glm::vec3(p.x + root.x, p.y, p.z + root.y);
        }
    }
    return m;
}

// Straight walk along +Z at `speed` units per frame with a vertical bob and knee lifts (which
// change heights but not the heading), starting at (x0, z0).
inline Motion straight_walk(int frames, float speed, float x0 = 0.0f, float z0 = 0.0f) {
    return build_motion(frames, kTemosFps, [&](int t, Pose& p, glm::vec2& root, double&) {
        const float phase = 0.6f * t;
        for (glm::vec3& q : p) q.y += 12.0f * std::sin(2.0f * phase);
        p[kLK].y += 40.0f * std::max(0.0f, std::sin(phase));
        p[kRK].y += 40.0f * std::max(0.0f, -std::sin(phase));
        root = glm::vec2(x0, z0 + speed * t);
    });
}

// Turning in place at `rate` radians per frame, from yaw `yaw0`.
inline Motion turn_in_place(int frames, double rate, double yaw0 = 0.0) {
    return build_motion(frames, kTemosFps, [&](int t, Pose&, glm::vec2& root, double& yaw) {
        root = glm::vec2(100.0f, -50.0f);
        yaw = yaw0 + rate * t;
    });
}

// A rich motion for round trips: a curved, accelerating path with changing yaw (several full turns),
// bobbing, and seeded per-joint noise.
inline Motion wandering_motion(int frames, unsigned seed, float fps = kTemosFps) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0.0f, 15.0f);
    std::vector<Pose> poses(frames);
    for (Pose& p : poses) {
        p = symmetric_mean_pose();
        for (glm::vec3& q : p) q += glm::vec3(noise(rng), noise(rng), noise(rng));
    }
    return build_motion(frames, fps, [&](int t, Pose& p, glm::vec2& root, double& yaw) {
        p = poses[t];
        yaw = 1.3 + 0.25 * t + 0.6 * std::sin(0.05 * t);
        root = glm::vec2(2500.0f + 800.0f * std::sin(0.031f * t) + 3.0f * t, -1200.0f + 600.0f * std::cos(0.017f * t));
    });
}

}  // namespace tv::test
