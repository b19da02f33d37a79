// Tests of the BVH export: the hierarchy, and a round trip through the project's own BVH reader
// and its forward kinematics (motion/bvh.h), which must reproduce the exporter's FK positions.
#include "motion/bvh_export.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "motion/bvh.h"
#include "motion/error.h"
#include "motion/export_frame.h"
#include "motion/file_io.h"
#include "motion/import.h"
#include "tests/motion/synthetic_body.h"
#include "tests/test_support.h"

namespace tv {
namespace {

namespace fs = std::filesystem;

// World positions (metres) of the 21 MMM joints read back from a BVH file by the importer's reader.
std::vector<glm::vec3> read_back(const BvhMotion& bvh) {
    const std::vector<glm::dvec3> world = bvh_world_positions(bvh);
    std::vector<int> index(kNumJoints);
    for (int j = 0; j < kNumJoints; ++j) {
        index[j] = bvh.find_joint(joint_display_name(j));
        EXPECT_GE(index[j], 0) << joint_display_name(j);
    }
    std::vector<glm::vec3> out(static_cast<size_t>(bvh.frames) * kNumJoints);
    for (int t = 0; t < bvh.frames; ++t)
        for (int j = 0; j < kNumJoints; ++j)
            out[static_cast<size_t>(t) * kNumJoints + j] =
                glm::vec3(world[static_cast<size_t>(t) * bvh.joints.size() + static_cast<size_t>(index[j])] / kBvhUnitsPerMetre);
    return out;
}

TEST(BvhExport, HierarchyHasTheMmmJointsAndEndSites) {
    const std::string dir = test::make_temp_dir("bvh_hierarchy");
    export_bvh(dir + "/walk.bvh", {test::synthetic_walk(30)}, {});
    const BvhMotion bvh = read_bvh(dir + "/walk.bvh");
    EXPECT_EQ(bvh.joints.size(), static_cast<size_t>(kNumJoints + 5));
    EXPECT_EQ(bvh.num_channels, 6 + 3 * (kNumJoints - 1));
    EXPECT_EQ(bvh.frames, 30);
    EXPECT_NEAR(bvh.frame_time, 0.08, 1e-8);
    EXPECT_EQ(bvh.joints[0].name, "Pelvis");
    EXPECT_EQ(bvh.joints[0].channels.size(), 6u);
    int end_sites = 0;
    for (const BvhJoint& j : bvh.joints) {
        if (j.end_site) {
            ++end_sites;
            continue;
        }
        const int mmm = [&] {
            for (int k = 0; k < kNumJoints; ++k)
                if (j.name == joint_display_name(k)) return k;
            return -1;
        }();
        ASSERT_GE(mmm, 0) << j.name;
        if (mmm != kRoot) {
            EXPECT_EQ(j.channels.size(), 3u);
            EXPECT_EQ(bvh.joints[static_cast<size_t>(j.parent)].name, joint_display_name(joint_parent(mmm)));
        }
    }
    EXPECT_EQ(end_sites, 5);
}

TEST(BvhExport, RoundTripThroughTheImportersReader) {
    const std::string dir = test::make_temp_dir("bvh_round_trip");
    Motion walk = test::synthetic_walk(50, 12.5f, 3.5f);  // turns more than 180 degrees
    const BvhExportReport report = export_bvh(dir + "/walk.bvh", {walk}, {});
    const BvhMotion bvh = read_bvh(dir + "/walk.bvh");
    const std::vector<Motion> expected = prepare_motions_for_export({walk}, 0);
    const FkError e = compare_positions(expected[0].joints, read_back(bvh));
    // The synthetic body is rigid: the file reproduces the input to the printed precision.
    EXPECT_LT(e.max, 1e-4);
    EXPECT_NEAR(e.max, report.per_motion[0].max, 1e-4);
    // Angles are unwrapped: no channel jumps by more than the motion does between two frames.
    for (int t = 1; t < bvh.frames; ++t)
        for (int c = 3; c < bvh.num_channels; ++c)
            EXPECT_LT(std::fabs(bvh.frame_values(t)[c] - bvh.frame_values(t - 1)[c]), 60.0) << "channel " << c << " frame " << t;
}

TEST(BvhExport, ResampledAndSeveralMotions) {
    const std::string dir = test::make_temp_dir("bvh_several");
    const std::vector<Motion> motions = {test::synthetic_walk(25), test::synthetic_walk(40, 12.5f, -1.0f)};
    const BvhExportReport report = export_bvh(dir + "/s.bvh", motions, {30});
    ASSERT_EQ(report.files, (std::vector<std::string>{dir + "/s_0.bvh", dir + "/s_1.bvh"}));
    EXPECT_FALSE(fs::exists(dir + "/s.bvh"));
    for (size_t i = 0; i < 2; ++i) {
        const BvhMotion bvh = read_bvh(report.files[i]);
        EXPECT_NEAR(bvh.fps(), 30.0, 1e-4);
        EXPECT_EQ(bvh.frames, static_cast<int>(std::floor((motions[i].frames() - 1) / 12.5 * 30 + 1e-6)) + 1);
        const std::vector<Motion> expected = prepare_motions_for_export({motions[i]}, 30);
        // Linear resampling shortens bones between original frames a little (see gltf tests).
        EXPECT_LT(compare_positions(expected[0].joints, read_back(bvh)).max, 6e-3);
    }
}

// Every Bandai Namco clip of dataset 1: import, export BVH, read back with the BVH reader; the
// file must reproduce the exporter's own FK (to the printed precision), whose error against the
// input is that of the rotation solver (see the glTF round trip for the per-joint table).
TEST(BvhExport, RoundTripOnBandaiClips) {
    const std::string data = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(data, "Bandai Namco dataset 1");
    const std::string dir = test::make_temp_dir("bandai");
    double total = 0.0, worst = 0.0, worst_file_vs_fk = 0.0, worst_exact = 0.0;
    size_t frames = 0;
    const std::vector<std::string> clips = test::list_files(data, ".bvh");
    for (const std::string& clip : clips) {
        const Motion m = load_motion_file(clip);
        const BvhExportReport report = export_bvh(dir + "/clip.bvh", {m}, {});
        const std::vector<glm::vec3> file = read_back(read_bvh(dir + "/clip.bvh"));
        const std::vector<Motion> expected = prepare_motions_for_export({m}, 0);
        const FkError e = compare_positions(expected[0].joints, file);
        worst_file_vs_fk = std::max(worst_file_vs_fk, std::fabs(e.max - report.per_motion[0].max));
        total += e.mean * m.frames();
        frames += static_cast<size_t>(m.frames());
        worst = std::max(worst, e.max);
        export_bvh(dir + "/exact.bvh", {m}, {0, true});
        worst_exact = std::max(worst_exact, compare_positions(expected[0].joints, read_back(read_bvh(dir + "/exact.bvh"))).max);
    }
    std::printf("BVH, Bandai Namco 1, %zu clips: FK error mean %.3f cm, max %.3f cm; --exact max %.5f cm\n", clips.size(),
                100 * total / frames, 100 * worst, 100 * worst_exact);
    EXPECT_LT(worst_exact, 1e-4);
    EXPECT_LT(worst_file_vs_fk, 1e-4);
    EXPECT_LT(total / frames, 0.005);
    EXPECT_LT(worst, 0.10);
}

// The whole import path: an exported BVH loads back with `--motion out.bvh` (the importer's
// "temos-viz" joint-mapping preset). The importer rescales every body to the MMM leg length and
// re-centres it, so the comparison is up to one uniform scale, in the export frame.
TEST(BvhExport, ImportsBackThroughLoadMotionFile) {
    const std::string dir = test::make_temp_dir("bvh_import");
    const Motion walk = test::synthetic_walk(40, 12.5f, 1.5f);
    export_bvh(dir + "/walk.bvh", {walk}, {});
    const Motion back = load_motion_file(dir + "/walk.bvh");
    ASSERT_EQ(back.frames(), walk.frames());
    EXPECT_NEAR(back.fps, 12.5f, 1e-4f);
    const Motion a = prepare_motions_for_export({walk}, 0)[0];
    Motion b = prepare_motions_for_export({back}, 0)[0];
    auto leg = [](const Motion& m) { return glm::length(m.at(0, kLK) - m.at(0, kLH)) + glm::length(m.at(0, kLA) - m.at(0, kLK)); };
    const float scale = leg(a) / leg(b);
    for (glm::vec3& p : b.joints) p *= scale;
    const FkError e = compare_positions(a.joints, b.joints);
    std::printf("export -> BVH -> load_motion_file: mean %.4f cm, max %.4f cm (importer scale undone: x%.4f)\n", 100 * e.mean,
                100 * e.max, scale);
    EXPECT_LT(e.max, 1e-3);  // the synthetic body is rigid; resampling and placement are exact
}

TEST(BvhExport, ExactModeReproducesNonRigidInput) {
    Motion m = test::synthetic_walk(30);
    for (int t = 0; t < m.frames(); ++t) m.at(t, kLW) += glm::vec3(0, 0, 10.0f * std::sin(0.5f * t));  // stretching forearm
    const std::string dir = test::make_temp_dir("bvh_exact");
    export_bvh(dir + "/exact.bvh", {m}, {0, true});
    export_bvh(dir + "/approx.bvh", {m}, {0, false});
    const std::vector<Motion> expected = prepare_motions_for_export({m}, 0);
    const BvhMotion exact = read_bvh(dir + "/exact.bvh");
    for (const BvhJoint& j : exact.joints) EXPECT_EQ(j.channels.size(), j.end_site ? 0u : 6u) << j.name;
    EXPECT_LT(compare_positions(expected[0].joints, read_back(exact)).max, 1e-5);
    EXPECT_GT(compare_positions(expected[0].joints, read_back(read_bvh(dir + "/approx.bvh"))).max, 1e-3);
}

// Euler angles near gimbal lock: a knee bent by 89.98 .. 90.02 degrees about X (BVH's middle
// axis) must come back exactly, not snapped to 90 (asin of a rounded matrix entry did that).
TEST(BvhExport, NearGimbalLockAnglesStayExact) {
    const RestSkeleton body = test::body_skeleton();
    Motion display = make_motion(5, 12.5f);
    for (int t = 0; t < 5; ++t) {
        std::array<glm::quat, kNumJoints> q;
        q.fill(glm::quat(1, 0, 0, 0));
        q[kLK] = glm::angleAxis(glm::radians(89.98f + 0.01f * t), glm::vec3(1, 0, 0));
        q[kRK] = glm::angleAxis(glm::radians(-90.0f), glm::vec3(1, 0, 0)) * glm::angleAxis(0.3f * t, glm::vec3(0, 1, 0));
        forward_kinematics_frame(body, glm::vec3(0, 0.95f, 0), q.data(), nullptr, &display.joints[static_cast<size_t>(t) * kNumJoints]);
    }
    const Motion m = test::to_temos(display);
    const std::string dir = test::make_temp_dir("bvh_gimbal");
    export_bvh(dir + "/g.bvh", {m}, {0, true});
    EXPECT_LT(compare_positions(prepare_motions_for_export({m}, 0)[0].joints, read_back(read_bvh(dir + "/g.bvh"))).max, 1e-5);
}

TEST(BvhExport, BadInputWritesNothing) {
    const std::string dir = test::make_temp_dir("bvh_bad");
    Motion nan = test::synthetic_walk(10);
    nan.at(2, kBT).z = std::nanf("");
    EXPECT_THROW(export_bvh(dir + "/a.bvh", {test::synthetic_walk(10), nan}, {}), InputError);
    EXPECT_THROW(export_bvh(dir + "/a.bvh", {make_motion(0, 12.5f)}, {}), InputError);
    EXPECT_THROW(export_bvh(dir + "/a.txt", {test::synthetic_walk(10)}, {}), InputError);
    EXPECT_THROW(export_bvh(dir + "/no/such/dir/a.bvh", {test::synthetic_walk(10)}, {}), InputError);
    EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace tv
