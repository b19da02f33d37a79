// Tests of limb speed, knee flexion and pelvis height (motion/body_stats.h): known values on
// hand-made motions, and a real walk against the same walk with its pose frozen (a glide).
#include "motion/body_stats.h"

#include <cmath>

#include <gtest/gtest.h>

#include "motion/import.h"
#include "synthetic_motion.h"
#include "tests/test_support.h"

namespace tv {
namespace {

// The first frame's pose carried along the root path of `m`: what a gliding body looks like.
Motion frozen_pose(const Motion& m) {
    Motion g = m;
    for (int t = 0; t < m.frames(); ++t)
        for (int j = 0; j < kNumJoints; ++j) g.at(t, j) = m.at(0, j) + (m.at(t, kRoot) - m.at(0, kRoot));
    return g;
}

TEST(BodyStats, AGlidingBodyHasNoLimbSpeed) {
    const Motion walk = test::straight_walk(40, 20.0f);
    const BodyStats b = body_stats(frozen_pose(walk));
    EXPECT_NEAR(b.limb_speed, 0.0, 1e-3);
}

TEST(BodyStats, LimbSpeedIsTheMeanSpeedOfWristsAndAnklesRelativeToTheRoot) {
    // The left wrist circles the root at radius 100 units, 0.5 rad per frame, while the whole body
    // travels; the other three stay still relative to the root.
    Motion m = test::build_motion(60, kTemosFps, [](int t, test::Pose& p, glm::vec2& root, double&) {
        p[kLW] = p[kRoot] + glm::vec3(100.0f * std::cos(0.5f * t), 0.0f, 100.0f * std::sin(0.5f * t));
        root = glm::vec2(5.0f * t, 30.0f * t);
    });
    const double chord = 2.0 * 100.0 * std::sin(0.25);  // distance moved per frame
    EXPECT_NEAR(body_stats(m).limb_speed, chord * kTemosFps / 4.0, 0.05);
}

TEST(BodyStats, RootSpeedIsTheSpeedAcrossTheFloor) {
    // 30 units along x and 40 along z per frame (50 across the floor) while bobbing 10 up and down.
    Motion m = test::build_motion(20, kTemosFps, [](int t, test::Pose& p, glm::vec2& root, double&) {
        root = glm::vec2(30.0f * t, 40.0f * t);
        p[kRoot].y += (t % 2) ? 10.0f : 0.0f;
    });
    EXPECT_NEAR(body_stats(m).root_speed, 50.0 * kTemosFps, 0.05);
    EXPECT_NEAR(body_stats(frozen_pose(m)).root_speed, 50.0 * kTemosFps, 0.05);
}

TEST(BodyStats, KneeFlexionAndPelvisHeightOfAKnownPose) {
    // Thighs straight down, shanks bent backwards by 60 degrees; the feet 0 units above the floor.
    Motion m = test::build_motion(5, kTemosFps, [](int t, test::Pose& p, glm::vec2&, double&) {
        for (int side = 0; side < 2; ++side) {
            const int hip = side ? kRH : kLH, knee = side ? kRK : kLK, ankle = side ? kRA : kLA;
            p[knee] = p[hip] - glm::vec3(0.0f, 250.0f, 0.0f);
            p[ankle] = p[knee] + 250.0f * glm::vec3(0.0f, -std::cos(M_PI / 3), -std::sin(M_PI / 3));
            p[side ? kRMrot : kLMrot] = p[ankle] - glm::vec3(0, 20, 0);
            p[side ? kRF : kLF] = p[ankle] - glm::vec3(0, 20, -100);
        }
        p[kRoot].y += static_cast<float>(t);  // heights 0..4 above the first frame: median +2
    });
    const BodyStats b = body_stats(m);
    EXPECT_NEAR(b.knee_flexion_deg, 60.0, 1e-3);
    // The floor is the soft minimum of the foot joints (motion/features.h), the same in every frame.
    const double floor = soft_min_floor(m);
    EXPECT_NEAR(b.pelvis_height, m.at(2, kRoot).y - floor, 1e-3);
}

TEST(BodyStats, ARealWalkStepsAndItsFrozenPoseDoesNot) {
    const std::string dir = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(dir, "Bandai Namco dataset 1");
    const Motion walk = load_motion_file(dir + "/dataset-1_walk_normal_001.bvh");
    const BodyStats real = body_stats(walk), glide = body_stats(frozen_pose(walk));
    std::printf("dataset-1_walk_normal_001: limb speed %.0f units/s (frozen pose %.1f), knee flexion %.1f deg, "
                "pelvis height %.0f units\n",
                real.limb_speed, glide.limb_speed, real.knee_flexion_deg, real.pelvis_height);
    EXPECT_GT(real.limb_speed, 500.0);
    EXPECT_LT(real.limb_speed, 900.0);
    EXPECT_LT(glide.limb_speed, 1.0);
    EXPECT_GT(real.knee_flexion_deg, 10.0);
    EXPECT_LT(real.knee_flexion_deg, 45.0);
    EXPECT_GT(real.pelvis_height, 450.0);
    EXPECT_LT(real.pelvis_height, 600.0);
}

}  // namespace
}  // namespace tv
