// Tests of the SMPL / SMPL-H -> MMM joint mapping.
#include "motion/smpl.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "motion/display_transform.h"
#include "motion/error.h"
#include "motion/features.h"
#include "tests/test_support.h"

namespace tv {
namespace {

// A rough standing SMPL body (metres, Y up, facing +Z, left side at +X), 22 joints.
std::vector<glm::vec3> smpl_standing() {
    return {
        {0.00f, 0.93f, 0.00f},   {0.07f, 0.84f, -0.01f},  {-0.07f, 0.84f, -0.01f}, {0.00f, 1.04f, -0.02f},
        {0.10f, 0.47f, 0.00f},   {-0.10f, 0.47f, 0.00f},  {0.00f, 1.17f, 0.00f},   {0.08f, 0.08f, -0.04f},
        {-0.08f, 0.08f, -0.04f}, {0.00f, 1.22f, 0.02f},   {0.11f, 0.02f, 0.09f},   {-0.11f, 0.02f, 0.09f},
        {0.00f, 1.43f, 0.00f},   {0.08f, 1.35f, 0.00f},   {-0.08f, 1.35f, 0.00f},  {0.00f, 1.52f, 0.04f},
        {0.18f, 1.37f, -0.01f},  {-0.18f, 1.37f, -0.01f}, {0.44f, 1.36f, -0.03f},  {-0.44f, 1.36f, -0.03f},
        {0.70f, 1.37f, -0.02f},  {-0.70f, 1.37f, -0.02f},
    };
}

TEST(Smpl, MapsTheCorrespondenceScalesAndMirrors) {
    const std::vector<glm::vec3> body = smpl_standing();
    const Motion m = smpl_joints_to_motion(body, 22, 20.0f, "h.npy");
    ASSERT_EQ(m.frames(), 1);
    EXPECT_EQ(m.fps, 20.0f);
    for (int j = 0; j < kNumJoints; ++j) {
        if (j == kLMrot || j == kRMrot) continue;
        const glm::vec3 s = body[kSmplhForMmm[j]];
        EXPECT_FLOAT_EQ(m.at(0, j).x, -s.x * kSmplToMmmScale) << j;
        EXPECT_FLOAT_EQ(m.at(0, j).y, s.y * kSmplToMmmScale) << j;
        EXPECT_FLOAT_EQ(m.at(0, j).z, s.z * kSmplToMmmScale) << j;
    }
    // In the TEMOS frame the right side is at +X and the body faces +Z (toes ahead of ankles).
    EXPECT_GT(m.at(0, kRS).x, m.at(0, kLS).x);
    EXPECT_GT(m.at(0, kRH).x, m.at(0, kLH).x);
    EXPECT_GT(m.at(0, kLF).z, m.at(0, kLA).z);
    // The heading of the mapped body is 0 in both modes, like the canonical KIT frame.
    EXPECT_NEAR(heading_angle(m, 0, HeadingMode::kHipsShoulders), 0.0, 0.05);
    // The display transform gives back the SMPL metres.
    const std::vector<glm::vec3> d = motion_to_display(m);
    EXPECT_NEAR(glm::length(d[kLW] - body[20]), 0.0f, 1e-6);
}

TEST(Smpl, HeelIsPlacedBehindAndBelowTheAnkleAndFollowsTheFoot) {
    const glm::vec3 ankle(0.08f, 0.08f, -0.04f), ball(0.11f, 0.02f, 0.09f);
    const glm::vec3 heel = approximate_heel(ankle, ball);
    EXPECT_LT(heel.z, ankle.z);          // behind
    EXPECT_LT(heel.y, ankle.y - 0.04f);  // well below the ankle
    EXPECT_NEAR(heel.y, 0.0f, 0.03f);    // near the floor the ball stands on
    EXPECT_NEAR(glm::length(heel - ankle), 0.57f * glm::length(ball - ankle), 1e-3);
    // Toe-off: the foot pitched down by 40 degrees about the ball lifts the heel.
    const float a = 0.7f;
    const glm::vec3 r = ankle - ball;
    const glm::vec3 pitched_ankle = ball + glm::vec3(r.x, r.y * std::cos(a) - r.z * std::sin(a), r.y * std::sin(a) + r.z * std::cos(a));
    EXPECT_GT(approximate_heel(pitched_ankle, ball).y, heel.y + 0.05f);
    EXPECT_EQ(approximate_heel(ankle, ankle), ankle);
}

TEST(Smpl, NpyShapesAnd73JointHeels) {
    NpyArray a;
    a.shape = {2, 52, 3};
    for (int t = 0; t < 2; ++t)
        for (int j = 0; j < 52; ++j) {
            const glm::vec3 p = j < 22 ? smpl_standing()[j] + glm::vec3(0.0f, 0.0f, 0.1f * t) : glm::vec3(0.3f);
            a.data.insert(a.data.end(), {p.x, p.y, p.z});
        }
    EXPECT_TRUE(is_smpl_joint_array(a));
    const Motion m = smpl_npy_to_motion(a, 20.0f, "h.npy");
    EXPECT_EQ(m.frames(), 2);
    EXPECT_NEAR(m.at(1, kRoot).z - m.at(0, kRoot).z, 0.1f * kSmplToMmmScale, 1e-3);
    // 73 joints: the true heels at 59 and 62 are used.
    std::vector<glm::vec3> j73(73, glm::vec3(0.0f));
    for (int j = 0; j < 22; ++j) j73[j] = smpl_standing()[j];
    j73[59] = glm::vec3(0.09f, 0.01f, -0.09f);
    j73[62] = glm::vec3(-0.09f, 0.01f, -0.09f);
    const Motion h = smpl_joints_to_motion(j73, 73, 30.0f);
    EXPECT_FLOAT_EQ(h.at(0, kLMrot).x, -0.09f * kSmplToMmmScale);
    EXPECT_FLOAT_EQ(h.at(0, kRMrot).z, -0.09f * kSmplToMmmScale);
    // Bad shapes and values.
    NpyArray bad = a;
    bad.shape = {4, 26, 3};  // same number of values, unsupported joint count
    EXPECT_FALSE(is_smpl_joint_array(bad));
    EXPECT_THROW(smpl_npy_to_motion(bad, 20.0f, "b.npy"), InputError);
    EXPECT_THROW(smpl_joints_to_motion(std::vector<glm::vec3>(21), 21, 20.0f), InputError);
    std::vector<glm::vec3> nan = smpl_standing();
    nan[4].y = std::nanf("");
    EXPECT_THROW(smpl_joints_to_motion(nan, 22, 20.0f, "n.npy"), InputError);
}

}  // namespace
}  // namespace tv
