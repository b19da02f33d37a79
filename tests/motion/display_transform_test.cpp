// Tests of the TEMOS -> display frame conversion.
#include "motion/display_transform.h"

#include <gtest/gtest.h>

#include "synthetic_motion.h"
#include "tests/test_support.h"

namespace tv {
namespace {

TEST(DisplayTransform, MirrorsXAndScalesToMetres) {
    const glm::vec3 d = temos_to_display(glm::vec3(640.0f, 320.0f, -1280.0f));
    EXPECT_FLOAT_EQ(d.x, -1.0f);
    EXPECT_FLOAT_EQ(d.y, 0.5f);
    EXPECT_FLOAT_EQ(d.z, -2.0f);
    const glm::vec3 back = display_to_temos(d);
    EXPECT_NEAR(back.x, 640.0f, 1e-3);
    EXPECT_NEAR(back.y, 320.0f, 1e-3);
    EXPECT_NEAR(back.z, -1280.0f, 1e-3);
    EXPECT_FLOAT_EQ(kDisplayScale * 640.0f, 1.0f);
}

TEST(DisplayTransform, BodyBecomesRightHandedAndHumanSized) {
    // In the TEMOS frame the body faces +Z with its right side at +X (a mirror image). In the
    // display frame it still faces +Z, so a right-handed viewer needs its right side at -X.
    const Motion m = test::build_motion(1, kTemosFps, [](int, test::Pose&, glm::vec2&, double&) {});
    ASSERT_GT(m.at(0, kRS).x, m.at(0, kLS).x);
    const std::vector<glm::vec3> d = motion_to_display(m, {true});
    EXPECT_LT(d[kRS].x, d[kLS].x);
    EXPECT_LT(d[kRH].x, d[kLH].x);
    // Toes in front of the heels (+Z): the facing direction is unchanged.
    EXPECT_GT(d[kLF].z, d[kLMrot].z);
    // Right-handed: for a person, (towards the left) x (up) = forward. Here +X x +Y = +Z.
    const glm::vec3 left = d[kLS] - d[kRS];
    EXPECT_GT(glm::cross(left, glm::vec3(0, 1, 0)).z, 0.0f);
    // Root ~543 units: 0.85 m; head near 1.2 m: the mean pose of the normalised body.
    EXPECT_NEAR(d[kRoot].y, (543.0f - motion_min_height(m)) / 640.0f, 0.01f);
    EXPECT_GT(d[kBUN].y, 1.1f);
    EXPECT_LT(d[kBUN].y, 1.4f);
}

TEST(DisplayTransform, FloorAtZeroPutsTheLowestJointOnTheGround) {
    Motion m = test::straight_walk(20, 10.0f);
    for (glm::vec3& p : m.joints) p.y += 250.0f;
    const float lo = motion_min_height(m);
    const std::vector<glm::vec3> raw = motion_to_display(m), grounded = motion_to_display(m, {true});
    float min_y = 1e9f;
    for (size_t i = 0; i < raw.size(); ++i) {
        EXPECT_NEAR(grounded[i].y, raw[i].y - lo * kDisplayScale, 1e-5);
        EXPECT_EQ(grounded[i].x, raw[i].x);
        min_y = std::min(min_y, grounded[i].y);
    }
    EXPECT_NEAR(min_y, 0.0f, 1e-6);
    const Motion back = motion_from_display(raw, m.fps);
    ASSERT_EQ(back.frames(), m.frames());
    for (size_t i = 0; i < m.joints.size(); ++i) EXPECT_NEAR(glm::length(back.joints[i] - m.joints[i]), 0.0f, 1e-3);
    EXPECT_THROW(motion_from_display(std::vector<glm::vec3>(20), 12.5f), std::invalid_argument);
    EXPECT_EQ(motion_min_height(make_motion(0, 12.5f)), 0.0f);
}

}  // namespace
}  // namespace tv
