// Tests of foot contact states and the foot-skating ratio.
#include "motion/foot_contact.h"

#include <gtest/gtest.h>

#include "motion/import.h"
#include "motion/resample.h"
#include "synthetic_motion.h"
#include "tests/test_support.h"

namespace tv {
namespace {

// A body standing still, with the left foot (heel + toe) sliding forward by `slide` units per
// frame during frames [a, b) and the right foot lifted by `lift` units during frames [c, d).
Motion feet_motion(int frames, float fps, float slide, int a, int b, float lift, int c, int d) {
    return test::build_motion(frames, fps, [=](int t, test::Pose& p, glm::vec2&, double&) {
        const int slid = std::min(std::max(t - a, 0), b - a);
        p[kLMrot].z += slide * slid;
        p[kLF].z += slide * slid;
        if (t >= c && t < d) {
            p[kRMrot].y += lift;
            p[kRF].y += lift;
        }
    });
}

TEST(FootContact, StandingStillIsPlanted) {
    const Motion m = test::build_motion(10, kTemosFps, [](int, test::Pose&, glm::vec2&, double&) {});
    // Toes 0.4 units above the floor, heels 21: both at their rest levels, both planted.
    const auto s = foot_states(m);
    ASSERT_EQ(s.size(), 10u);
    for (const auto& f : s)
        for (FootState x : f) EXPECT_EQ(x, FootState::kPlanted);
    EXPECT_EQ(foot_skating_ratio(m), 0.0);
}

TEST(FootContact, SlidingAndLiftedFeetAreClassified) {
    // Left foot slides 40 units per frame (above the 25 threshold) during frames 5..9; the right
    // foot is 200 units up during 12..15.
    const Motion m = feet_motion(20, kTemosFps, 40.0f, 5, 10, 200.0f, 12, 16);
    const auto s = foot_states(m);
    for (int t = 0; t < 20; ++t) {
        // Frame t's speed is the move from t - 1 to t: frames 6..10 see the slide.
        const FootState left = t >= 6 && t <= 10 ? FootState::kSliding : FootState::kPlanted;
        EXPECT_EQ(s[t][0], left) << t;  // LMrot
        EXPECT_EQ(s[t][1], left) << t;  // LF
        // Low in both t-1 and t is required: frame 16, the first one back down, is still air.
        const FootState right = t >= 12 && t <= 16 ? FootState::kAir : FootState::kPlanted;
        EXPECT_EQ(s[t][2], right) << t;
        EXPECT_EQ(s[t][3], right) << t;
    }
    EXPECT_DOUBLE_EQ(foot_skating_ratio(m), 5.0 / 20.0);
    // 12 units up (over the 10-unit tolerance) is already off the ground; 8 is not.
    EXPECT_EQ(foot_states(feet_motion(20, kTemosFps, 0.0f, 0, 0, 12.0f, 12, 16))[13][3], FootState::kAir);
    EXPECT_EQ(foot_states(feet_motion(20, kTemosFps, 0.0f, 0, 0, 8.0f, 12, 16))[13][3], FootState::kPlanted);
    // Below the speed threshold nothing slides; a looser height threshold makes the lifted
    // foot count as low (and it is not moving, so planted).
    EXPECT_EQ(foot_skating_ratio(feet_motion(20, kTemosFps, 20.0f, 5, 10, 0.0f, 0, 0)), 0.0);
    FootContactParams loose;
    loose.tolerance = 400.0f;
    EXPECT_EQ(foot_states(m, loose)[13][2], FootState::kPlanted);
}

TEST(FootContact, AFootThatNeverComesDownIsInTheAir) {
    // One-legged stand: the right foot hovers 120 units up the whole time, swaying sideways.
    const Motion m = test::build_motion(15, kTemosFps, [](int t, test::Pose& p, glm::vec2&, double&) {
        for (int j : {kRMrot, kRF}) p[j] += glm::vec3(30.0f * (t % 2), 120.0f, 0.0f);
    });
    for (const auto& f : foot_states(m)) {
        EXPECT_EQ(f[0], FootState::kPlanted);
        EXPECT_EQ(f[2], FootState::kAir);
        EXPECT_EQ(f[3], FootState::kAir);
    }
    EXPECT_EQ(foot_skating_ratio(m), 0.0);
    // With a 150-unit `height` it would count as touching (and sliding).
    FootContactParams p;
    p.height = 150.0f;
    EXPECT_GT(foot_skating_ratio(m, p), 0.9);
}

TEST(FootContact, SpeedThresholdScalesWithTheFrameRate) {
    // 5 units per 100-Hz frame = 40 units per 1/12.5 s: sliding. 2 units = 16: planted.
    EXPECT_GT(foot_skating_ratio(feet_motion(40, kKitFps, 5.0f, 0, 40, 0.0f, 0, 0)), 0.9);
    EXPECT_EQ(foot_skating_ratio(feet_motion(40, kKitFps, 2.0f, 0, 40, 0.0f, 0, 0)), 0.0);
    // The same motion at 12.5 and 100 fps gives the same states on shared frames.
    const Motion slow = feet_motion(21, kTemosFps, 30.0f, 3, 9, 150.0f, 10, 14);
    const Motion fast = upsample_linear(slow);
    const auto a = foot_states(slow), b = foot_states(fast);
    for (int t = 1; t < slow.frames(); ++t)
        EXPECT_EQ(a[t][0], b[8 * t][0]) << t;
}

TEST(FootContact, HeightIsAboveTheMotionsOwnFloor) {
    // Lifting the whole motion by 1000 units changes nothing: the floor moves with it.
    Motion m = feet_motion(20, kTemosFps, 40.0f, 5, 10, 200.0f, 12, 16);
    const auto before = foot_states(m);
    for (glm::vec3& p : m.joints) p.y += 1000.0f;
    EXPECT_EQ(foot_states(m), before);
    EXPECT_TRUE(foot_states(make_motion(0, kTemosFps)).empty());
    EXPECT_EQ(foot_skating_ratio(make_motion(0, kTemosFps)), 0.0);
    EXPECT_EQ(foot_states(test::straight_walk(1, 0.0f)).size(), 1u);
}

TEST(FootContact, RealWalksHaveLowSkatingAndPlantedFeet) {
    // Captured walks: toes are planted in most frames and rarely slide; the same walks with the
    // trajectory stretched x1.3 (stance feet dragged along) skate several times more, and a
    // motion dragged forward by 40 units per frame skates everywhere.
    const std::string dir = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(dir, "Bandai Namco dataset 1");
    double sum = 0.0, worst = 0.0, stretched_sum = 0.0;
    int clips = 0;
    for (const std::string& path : test::list_files(dir, ".bvh")) {
        if (path.find("_walk_") == std::string::npos) continue;
        const Motion m = load_motion_file(path);
        const double r = foot_skating_ratio(m);
        int planted = 0;
        for (const auto& f : foot_states(m))
            for (FootState s : f) planted += s == FootState::kPlanted;
        EXPECT_GT(planted, m.frames() / 2) << path;  // a toe is down in more than half the frames
        Motion stretched = m;
        for (int t = 0; t < m.frames(); ++t) {
            const glm::vec3 r0 = m.at(t, kRoot) - m.at(0, kRoot);
            for (int j = 0; j < kNumJoints; ++j) stretched.at(t, j) += glm::vec3(0.3f * r0.x, 0.0f, 0.3f * r0.z);
        }
        stretched_sum += foot_skating_ratio(stretched);
        sum += r;
        worst = std::max(worst, r);
        ++clips;
        if (clips == 1) {
            Motion dragged = m;
            for (int t = 0; t < m.frames(); ++t)
                for (int j = 0; j < kNumJoints; ++j) dragged.at(t, j).z += 40.0f * t;
            EXPECT_GT(foot_skating_ratio(dragged), 0.9) << path;
        }
    }
    ASSERT_GT(clips, 0);
    std::printf("foot skating on %d Bandai walks: mean %.3f, worst %.3f; trajectory stretched x1.3: mean %.3f\n",
                clips, sum / clips, worst, stretched_sum / clips);
    EXPECT_LT(sum / clips, 0.08);
    EXPECT_GT(stretched_sum / clips, 3.0 * sum / clips);
}

}  // namespace
}  // namespace tv
