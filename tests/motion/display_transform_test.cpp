// Tests of the TEMOS -> display frame conversion.
#include "motion/display_transform.h"

#include <gtest/gtest.h>

#include "synthetic_motion.h"
#include "tests/test_support.h"

namespace tv {
namespace {

TEST(DisplayTransform, MirrorsXAndScalesToMetres) {
    // 1.8 mm per unit.
    const glm::vec3 d = temos_to_display(glm::vec3(1000.0f, 500.0f, -2000.0f));
    EXPECT_FLOAT_EQ(d.x, -1.8f);
    EXPECT_FLOAT_EQ(d.y, 0.9f);
    EXPECT_FLOAT_EQ(d.z, -3.6f);
    const glm::vec3 back = display_to_temos(d);
    EXPECT_NEAR(back.x, 1000.0f, 1e-3);
    EXPECT_NEAR(back.y, 500.0f, 1e-3);
    EXPECT_NEAR(back.z, -2000.0f, 1e-3);
}

TEST(DisplayTransform, HeadBallSitsOnTheNeckAndEndsAtTheMmmHeadTop) {
    // Head segment of the MMM reference model: 130 units above BUN, i.e. 0.234 m.
    EXPECT_NEAR(2.0f * kDisplayHeadRadius, 0.234f, 1e-6f);
    const glm::vec3 c = display_head_centre({0.0f, 1.40f, 0.0f}, {0.0f, 1.45f, 0.0f});
    EXPECT_NEAR(c.y + kDisplayHeadRadius, 1.45f + 0.234f, 1e-6f);
    // A neck bent forward (+Z) tilts the head with it.
    const glm::vec3 t = display_head_centre({0.0f, 1.40f, 0.0f}, {0.0f, 1.45f, 0.05f});
    EXPECT_NEAR(t.z - 0.05f, t.y - 1.45f, 1e-6f);
    // No neck length: straight up.
    EXPECT_EQ(display_head_centre({1, 2, 3}, {1, 2, 3}), glm::vec3(1.0f, 2.0f + kDisplayHeadRadius, 3.0f));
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
    // Root ~543 units: 0.98 m; the upper neck near 1.3 m: KIT's mean pose (over all its actions,
    // bending ones included, so lower than a standing body's).
    EXPECT_NEAR(d[kRoot].y, (543.0f - motion_min_height(m)) * kDisplayScale, 0.01f);
    EXPECT_GT(d[kBUN].y, 1.2f);
    EXPECT_LT(d[kBUN].y, 1.5f);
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
