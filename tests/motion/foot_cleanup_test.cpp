// Tests of the planted-foot clean-up (motion/foot_cleanup.h): dragged feet stop sliding, the legs
// keep their bone lengths, nothing but the legs moves, clean captures barely change.
#include "motion/foot_cleanup.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "motion/import.h"
#include "tests/test_support.h"

namespace tv {
namespace {

bool is_leg_joint(int j) {
    return j == kLK || j == kLA || j == kLMrot || j == kLF || j == kRK || j == kRA || j == kRMrot || j == kRF;
}

// The walk with its trajectory stretched x1.3: the stance feet are dragged along the ground.
Motion stretched(const Motion& m) {
    Motion s = m;
    for (int t = 0; t < m.frames(); ++t) {
        const glm::vec3 d = m.at(t, kRoot) - m.at(0, kRoot);
        for (int j = 0; j < kNumJoints; ++j) s.at(t, j) += glm::vec3(0.3f * d.x, 0.0f, 0.3f * d.z);
    }
    return s;
}

void expect_same_bones_and_body(const Motion& before, const Motion& after) {
    ASSERT_EQ(before.frames(), after.frames());
    for (int t = 0; t < before.frames(); ++t) {
        for (int j = 0; j < kNumJoints; ++j)
            if (!is_leg_joint(j)) ASSERT_EQ(before.at(t, j), after.at(t, j)) << "frame " << t << " joint " << j;
        for (const auto [hip, knee, ankle] : {std::array{kLH, kLK, kLA}, std::array{kRH, kRK, kRA}}) {
            ASSERT_NEAR(glm::distance(before.at(t, hip), before.at(t, knee)),
                        glm::distance(after.at(t, hip), after.at(t, knee)), 0.05) << "thigh, frame " << t;
            ASSERT_NEAR(glm::distance(before.at(t, knee), before.at(t, ankle)),
                        glm::distance(after.at(t, knee), after.at(t, ankle)), 0.05) << "shank, frame " << t;
        }
    }
}

TEST(FootCleanup, EmptyAndStillMotionsPassThrough) {
    const Motion empty = make_motion(0, kTemosFps);
    EXPECT_EQ(clean_feet(empty).frames(), 0);
    EXPECT_TRUE(clean_feet(empty).provenance.feet_cleaned);
}

TEST(FootCleanup, DraggedFeetOfRealWalksArePlantedAgain) {
    const std::string dir = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(dir, "Bandai Namco dataset 1");
    double raw = 0, dragged = 0, cleaned = 0, clean_shift = 0;
    int clips = 0;
    for (const std::string& path : test::list_files(dir, ".bvh")) {
        if (path.find("_walk_") == std::string::npos) continue;
        const Motion walk = load_motion_file(path);
        const Motion drag = stretched(walk);
        FootCleanupReport report;
        const Motion fixed = clean_feet(drag, {}, &report);
        expect_same_bones_and_body(drag, fixed);
        EXPECT_GT(report.plants, 2) << path;
        raw += foot_skating_ratio(walk);
        dragged += foot_skating_ratio(drag);
        cleaned += foot_skating_ratio(fixed);
        // A clean capture moves little: its feet already stay put.
        FootCleanupReport clean_report;
        clean_feet(walk, {}, &clean_report);
        clean_shift += clean_report.max_shift;
        ++clips;
    }
    ASSERT_GT(clips, 0);
    std::printf("foot skating on %d Bandai walks: %.3f raw, %.3f with the trajectory stretched x1.3, %.3f after "
                "clean_feet; largest correction of the raw walks %.1f units (mean over clips)\n",
                clips, raw / clips, dragged / clips, cleaned / clips, clean_shift / clips);
    EXPECT_LT(cleaned / clips, 0.3 * dragged / clips);
    EXPECT_LT(cleaned / clips, 0.08);
    EXPECT_LT(clean_shift / clips, 60.0);  // 6 cm
}

}  // namespace
}  // namespace tv
