// Tests of the closed-form rotation solver on synthetic motions whose rotations are known: the
// motions are made by forward kinematics from a hand-built skeleton, then solved back.
//
// Documented bounds: on rigid motions (constant bone lengths, the solver's own skeleton model)
// FK of the solved rotations reproduces the input to 1e-5 m; in exact mode to 1e-5 m whatever the
// bone lengths do. With bone lengths that vary over time (real data), the non-exact error is the
// length variation accumulated along the chain; the test below with +-2 % noise bounds it by 3 cm.
#include "motion/rotation_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>

#include "motion/error.h"
#include "motion/export_frame.h"
#include "motion/import.h"
#include "tests/motion/synthetic_body.h"
#include "tests/test_support.h"

namespace tv {
namespace {

constexpr float kPi = 3.14159265358979f;

using Pose = std::array<glm::quat, kNumJoints>;
Pose identity_pose() {
    Pose p;
    p.fill(glm::quat(1, 0, 0, 0));
    return p;
}

// A motion from per-frame local rotations and root positions on the shared synthetic body (tests/motion/synthetic_body.h).
Motion motion_from_poses(const std::vector<Pose>& poses, const std::vector<glm::vec3>& roots, float fps = 12.5f) {
    const RestSkeleton gen = test::body_skeleton();
    Motion m = make_motion(static_cast<int>(poses.size()), fps);
    for (size_t t = 0; t < poses.size(); ++t)
        forward_kinematics_frame(gen, roots[t], poses[t].data(), nullptr, &m.joints[t * kNumJoints]);
    return m;
}

struct Solved {
    RestSkeleton rest;
    SolvedMotion motion;
    FkError error;
};

Solved solve(const Motion& m, bool exact = false) {
    Solved s;
    validate_motion_for_export(m, "synthetic");
    s.rest = build_rest_skeleton({&m});
    s.motion = solve_rotations(m, s.rest, SolveOptions{exact});
    s.error = compare_positions(m.joints, forward_kinematics(s.rest, s.motion));
    return s;
}

// Angle between two rotations, sign-independent.
float rotation_distance(const glm::quat& a, const glm::quat& b) {
    return 2.0f * std::acos(std::min(1.0f, std::fabs(glm::dot(glm::normalize(a), glm::normalize(b)))));
}

void expect_unit_and_continuous(const SolvedMotion& s) {
    for (int t = 0; t < s.frames; ++t)
        for (int j = 0; j < kNumJoints; ++j) {
            const glm::quat& q = s.rotation(t, j);
            EXPECT_NEAR(glm::length(q), 1.0f, 1e-5f) << "frame " << t << " joint " << joint_code(j);
            if (t > 0) EXPECT_GE(glm::dot(q, s.rotation(t - 1, j)), 0.0f) << "hemisphere flip at frame " << t << " joint " << joint_code(j);
        }
}

TEST(RotationSolver, TPoseSolvesToIdentityAndRestMatchesBody) {
    std::vector<Pose> poses(5, identity_pose());
    std::vector<glm::vec3> roots(5, glm::vec3(0.3f, 0.95f, -0.2f));
    const Solved s = solve(motion_from_poses(poses, roots));
    EXPECT_LT(s.error.max, 1e-5);
    for (int t = 0; t < 5; ++t)
        for (int j = 0; j < kNumJoints; ++j)
            EXPECT_LT(rotation_distance(s.motion.rotation(t, j), glm::quat(1, 0, 0, 0)), 1e-3f) << joint_code(j);
    // The rest skeleton is the body itself, standing on the floor (toes and heels at y = 0).
    const auto o = test::body_offsets();
    for (int j = 1; j < kNumJoints; ++j) EXPECT_LT(glm::length(s.rest.offsets[j] - o[j]), 1e-5f) << joint_code(j);
    EXPECT_NEAR(s.rest.world[kLF].y, 0.0f, 1e-5f);
    EXPECT_NEAR(s.rest.world[kRMrot].y, 0.0f, 1e-5f);
    EXPECT_NEAR(s.rest.offsets[kRoot].y, 0.95f, 1e-5f);
    EXPECT_EQ(s.rest.offsets[kRoot].x, 0.0f);
}

TEST(RotationSolver, RotatingRootIsRecoveredWithContinuousQuaternions) {
    std::vector<Pose> poses;
    std::vector<glm::vec3> roots;
    std::vector<glm::quat> truth;
    for (int t = 0; t < 60; ++t) {
        // One and a half turns about Y with a wobbling tilt, walking forward.
        const glm::quat q = glm::angleAxis(3.0f * kPi * t / 59.0f, glm::vec3(0, 1, 0)) *
                            glm::angleAxis(0.3f * std::sin(0.4f * t), glm::vec3(1, 0, 0));
        Pose p = identity_pose();
        p[kRoot] = q;
        poses.push_back(p);
        truth.push_back(q);
        roots.push_back({0.05f * t, 0.95f, 0.02f * t});
    }
    const Solved s = solve(motion_from_poses(poses, roots));
    EXPECT_LT(s.error.max, 1e-5);
    expect_unit_and_continuous(s.motion);
    for (int t = 0; t < 60; ++t) {
        EXPECT_LT(rotation_distance(s.motion.rotation(t, kRoot), truth[t]), 1e-3f) << "frame " << t;
        EXPECT_LT(glm::length(s.motion.root_translation[t] - roots[t]), 1e-6f);
        for (int j = 1; j < kNumJoints; ++j)
            EXPECT_LT(rotation_distance(s.motion.rotation(t, j), glm::quat(1, 0, 0, 0)), 2e-3f) << joint_code(j);
    }
}

TEST(RotationSolver, ElbowBendIsAHingeRotation) {
    std::vector<Pose> poses;
    std::vector<glm::vec3> roots(25, glm::vec3(0, 0.95f, 0));
    for (int t = 0; t < 25; ++t) {
        Pose p = identity_pose();
        // Left forearm bends forward (+X towards +Z: about -Y) from straight to 120 degrees;
        // right forearm likewise (-X towards +Z: about +Y).
        const float a = (2.0f * kPi / 3.0f) * t / 24.0f;
        p[kLE] = glm::angleAxis(a, glm::vec3(0, -1, 0));
        p[kRE] = glm::angleAxis(a, glm::vec3(0, 1, 0));
        poses.push_back(p);
    }
    const Solved s = solve(motion_from_poses(poses, roots));
    EXPECT_LT(s.error.max, 1e-5);
    expect_unit_and_continuous(s.motion);
    for (int t = 0; t < 25; ++t) {
        EXPECT_LT(rotation_distance(s.motion.rotation(t, kLE), poses[t][kLE]), 1e-3f) << "frame " << t;
        EXPECT_LT(rotation_distance(s.motion.rotation(t, kRE), poses[t][kRE]), 1e-3f) << "frame " << t;
        EXPECT_LT(rotation_distance(s.motion.rotation(t, kLS), glm::quat(1, 0, 0, 0)), 1e-3f) << "shoulder twisted at frame " << t;
    }
}

TEST(RotationSolver, StraightArmCarriesTwistWithoutJumps) {
    // A straight arm swings from the T-pose to pointing forward and up: its plane is undefined
    // throughout, so the twist must come from the carried normal and stay smooth.
    std::vector<Pose> poses;
    std::vector<glm::vec3> roots(40, glm::vec3(0, 0.95f, 0));
    for (int t = 0; t < 40; ++t) {
        Pose p = identity_pose();
        const float a = 0.5f * kPi * t / 39.0f;
        p[kLS] = glm::angleAxis(a, glm::vec3(0, -1, 0)) * glm::angleAxis(0.4f * a, glm::vec3(0, 0, 1));
        poses.push_back(p);
    }
    const Solved s = solve(motion_from_poses(poses, roots));
    EXPECT_LT(s.error.max, 1e-5);
    expect_unit_and_continuous(s.motion);
    for (int t = 1; t < 40; ++t) {
        // Consecutive input poses differ by about 2.3 degrees; no solved joint may jump more.
        for (int j = 0; j < kNumJoints; ++j)
            EXPECT_LT(rotation_distance(s.motion.rotation(t, j), s.motion.rotation(t - 1, j)), 0.06f)
                << "joint " << joint_code(j) << " frame " << t;
        // The elbow stays unbent.
        EXPECT_LT(rotation_distance(s.motion.rotation(t, kLE), glm::quat(1, 0, 0, 0)), 1e-3f);
    }
}

TEST(RotationSolver, HalfTurnInPlaceWithBentKneesStaysInOneHemisphere) {
    std::vector<Pose> poses;
    std::vector<glm::vec3> roots;
    for (int t = 0; t < 30; ++t) {
        Pose p = identity_pose();
        p[kRoot] = glm::angleAxis(kPi * t / 29.0f, glm::vec3(0, 1, 0));
        p[kLH] = glm::angleAxis(-0.4f, glm::vec3(1, 0, 0));  // thigh forward
        p[kLK] = glm::angleAxis(0.7f, glm::vec3(1, 0, 0));   // shin back
        p[kRH] = glm::angleAxis(-0.2f, glm::vec3(1, 0, 0));
        p[kRK] = glm::angleAxis(0.3f, glm::vec3(1, 0, 0));
        poses.push_back(p);
        roots.push_back({0, 0.9f, 0});
    }
    const Solved s = solve(motion_from_poses(poses, roots));
    EXPECT_LT(s.error.max, 1e-5);
    expect_unit_and_continuous(s.motion);
    // Facing -Z at the end: the root turned by 180 degrees about +Y.
    EXPECT_LT(rotation_distance(s.motion.rotation(29, kRoot), glm::angleAxis(kPi, glm::vec3(0, 1, 0))), 1e-3f);
    for (int t = 0; t < 30; ++t) {
        EXPECT_LT(rotation_distance(s.motion.rotation(t, kLK), poses[t][kLK]), 1e-3f);
        EXPECT_LT(rotation_distance(s.motion.rotation(t, kLH), poses[t][kLH]), 1e-3f);
    }
}

TEST(RotationSolver, RandomPosesWithNoisyBoneLengths) {
    std::mt19937 rng(7);
    std::normal_distribution<float> angle(0.0f, 0.5f);
    std::uniform_real_distribution<float> noise(-0.02f, 0.02f);
    const RestSkeleton gen = test::body_skeleton();
    Motion m = make_motion(50, 12.5f);
    Pose p = identity_pose();
    for (int t = 0; t < 50; ++t) {
        // A random walk in rotation space, so frames are related as in real motion.
        for (int j = 0; j < kNumJoints; ++j)
            if (!joint_is_leaf(j))
                p[j] = glm::normalize(p[j] * glm::angleAxis(0.2f * std::fabs(angle(rng)),
                                                            glm::normalize(glm::vec3(angle(rng), angle(rng), angle(rng)) + 1e-3f)));
        RestSkeleton noisy = gen;
        for (int j = 1; j < kNumJoints; ++j) noisy.offsets[j] *= 1.0f + noise(rng);
        forward_kinematics_frame(noisy, glm::vec3(0.01f * t, 0.95f, 0), p.data(), nullptr, &m.joints[t * kNumJoints]);
    }
    const Solved approx = solve(m, false);
    const Solved exact = solve(m, true);
    expect_unit_and_continuous(approx.motion);
    EXPECT_LT(exact.error.max, 1e-5);
    EXPECT_LT(approx.error.max, 0.03);
    EXPECT_GT(approx.error.max, 1e-4);  // the noise is visible without exact mode
    std::printf("noisy bone lengths (+-2%%): FK error mean %.3f cm, max %.3f cm; exact mode max %.2g m\n",
                100 * approx.error.mean, 100 * approx.error.max, exact.error.max);
}

// Real captures: the solved rotations must be smooth. A twist that is undefined (straight limb)
// or taken from a noisy plane shows up as a jump of up to 180 degrees between two frames; real
// joints at 12.5 fps turn far less (the largest steps are swinging shins in a sprint).
TEST(RotationSolver, SmoothOnBandaiClips) {
    const std::string data = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(data, "Bandai Namco dataset 1");
    std::array<float, kNumJoints> worst{};
    std::array<std::string, kNumJoints> worst_clip;
    std::vector<float> steps;
    for (const std::string& clip : test::list_files(data, ".bvh")) {
        const std::vector<Motion> m = prepare_motions_for_export({load_motion_file(clip)}, 0);
        const RestSkeleton rest = build_rest_skeleton({&m[0]});
        const SolvedMotion s = solve_rotations(m[0], rest);
        expect_unit_and_continuous(s);
        for (int t = 1; t < s.frames; ++t)
            for (int j = 0; j < kNumJoints; ++j) {
                const float step = rotation_distance(s.rotation(t, j), s.rotation(t - 1, j));
                steps.push_back(step);
                if (step > worst[j]) worst[j] = step, worst_clip[j] = clip.substr(clip.rfind('/') + 1);
            }
    }
    std::sort(steps.begin(), steps.end());
    std::printf("local rotation change per 12.5-fps frame: median %.2f deg, 99.9%% %.1f deg\n",
                steps[steps.size() / 2] * 180 / kPi, steps[steps.size() * 999 / 1000] * 180 / kPi);
    for (int j = 0; j < kNumJoints; ++j)
        if (!joint_is_leaf(j)) std::printf("  %-6s max %6.1f deg  %s\n", joint_code(j), worst[j] * 180 / kPi, worst_clip[j].c_str());
    // Measured: 99.9 % of steps under 86 degrees; without the hyperextension / rigid-foot sign rule
    // the limb-plane flips put it at 151 degrees. What remains above ~75 degrees is in the data:
    // sprint toe-offs where the imported heel (Mrot, placed from ankle and toe) swaps sides of the
    // ankle-toe line as the foot passes vertical (a 2 x 38 degree heel jump), and the fastest
    // arm swings of the dance clip.
    EXPECT_LT(steps[steps.size() * 999 / 1000] * 180 / kPi, 100.0f);
    EXPECT_LT(steps[steps.size() / 2] * 180 / kPi, 2.0f);
}

TEST(RotationSolver, RejectsEmptyNanAndZeroLengthBones) {
    Motion empty = make_motion(0, 12.5f);
    EXPECT_THROW(validate_motion_for_export(empty, "x"), InputError);
    std::vector<Pose> poses(3, identity_pose());
    std::vector<glm::vec3> roots(3, glm::vec3(0, 0.95f, 0));
    Motion nan = motion_from_poses(poses, roots);
    nan.at(1, kLE).y = std::nanf("");
    try {
        validate_motion_for_export(nan, "clip.npy");
        FAIL() << "NaN accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("frame 1, joint LE"), std::string::npos) << e.what();
    }
    Motion zero = motion_from_poses(poses, roots);
    zero.at(2, kLW) = zero.at(2, kLE);
    try {
        validate_motion_for_export(zero, "clip.npy");
        FAIL() << "zero-length bone accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("LE-LW"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace tv
