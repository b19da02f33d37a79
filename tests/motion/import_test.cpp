// Tests of load_motion_file (motion/import.h): dispatch by extension and shape, rates, labels and
// provenance, and the bad-input messages (file named, exit-2 class InputError).
#include "motion/import.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "motion/error.h"
#include "motion/features.h"
#include "motion/file_io.h"
#include "motion/npy.h"
#include "motion/resample.h"
#include "motion/retarget.h"
#include "tests/test_support.h"

namespace tv {
namespace {

// A plausible 12.5-fps MMM motion: the Bandai walk when available, else a synthetic stride.
Motion synthetic_walk(int frames) {
    Motion m = make_motion(frames, kTemosFps);
    for (int t = 0; t < frames; ++t)
        for (int j = 0; j < kNumJoints; ++j) {
            const float side = joint_side(j) == Side::Right ? 1.0f : joint_side(j) == Side::Left ? -1.0f : 0.0f;
            const float height = 540.0f - 25.0f * static_cast<float>(j % 5) * (j >= kLH ? 4.0f : -1.0f);
            m.at(t, j) = glm::vec3(60.0f * side, std::max(height, 20.0f), 20.0f * t + 10.0f * std::sin(0.5f * t + j));
        }
    return m;
}

void expect_same(const Motion& a, const Motion& b, float tol) {
    ASSERT_EQ(a.frames(), b.frames());
    for (size_t i = 0; i < a.joints.size(); ++i) {
        ASSERT_NEAR(a.joints[i].x, b.joints[i].x, tol) << i;
        ASSERT_NEAR(a.joints[i].y, b.joints[i].y, tol) << i;
        ASSERT_NEAR(a.joints[i].z, b.joints[i].z, tol) << i;
    }
}

std::string error_of(const std::string& path, const ImportOptions& options = {}) {
    try {
        load_motion_file(path, options);
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(Import, BvhBandaiAndCmu) {
    const std::string dir = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(dir, "Bandai Namco dataset 1");
    const std::string path = dir + "/dataset-1_walk_normal_001.bvh";
    const Motion m = load_motion_file(path);
    EXPECT_EQ(m.label, "dataset-1_walk_normal_001");
    EXPECT_EQ(m.provenance.source, path);
    EXPECT_EQ(m.provenance.source_frames, 195);
    EXPECT_NEAR(m.provenance.source_fps, 30.0, 1e-3);
    EXPECT_FLOAT_EQ(m.fps, kTemosFps);
    EXPECT_EQ(m.frames(), 81);
    // Same as the retargeter with the detected preset.
    expect_same(m, retarget_bvh(read_bvh(path), bandai_namco_mapping()), 0.0f);

    const std::string cmu = test::shared_data_dir() + "/fixtures/cmu/131_03.bvh";
    const Motion c = load_motion_file(cmu);
    EXPECT_EQ(c.label, "131_03");
    EXPECT_FLOAT_EQ(c.fps, kTemosFps);
    EXPECT_NEAR(c.provenance.source_fps, 120.0, 0.01);
}

TEST(Import, BvhWithCustomMappingFile) {
    const std::string dir = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(dir, "Bandai Namco dataset 1");
    const std::string tmp = test::make_temp_dir("mapping");
    write_file_atomically(tmp + "/map.json", R"({"base": "bandai-namco", "joints": {"BUN": "Neck"}})");
    ImportOptions options;
    options.mapping_path = tmp + "/map.json";
    const Motion m = load_motion_file(dir + "/dataset-1_bow_normal_001.bvh", options);
    EXPECT_EQ(m.at(0, kBUN), m.at(0, kBLN));
    write_file_atomically(tmp + "/bad.json", R"({"base": "bandai-namco", "joints": {"LK": "Knee"}})");
    options.mapping_path = tmp + "/bad.json";
    const std::string msg = error_of(dir + "/dataset-1_bow_normal_001.bvh", options);
    EXPECT_NE(msg.find(tmp + "/bad.json: joints.LK: BVH joint 'Knee' not found"), std::string::npos) << msg;
    options.mapping_path = tmp + "/missing.json";
    EXPECT_NE(error_of(dir + "/dataset-1_bow_normal_001.bvh", options).find("missing.json"), std::string::npos);
}

// The official sampling output: [T, 21, 3] float64 at 100 fps -> every 8th frame.
TEST(Import, NpyJointsAt100FpsAreDecimated) {
    const Motion walk = synthetic_walk(20);
    const Motion up = upsample_linear(walk, 8);  // (20 - 1) * 8 + 1 = 153 frames at 100 fps
    const std::string tmp = test::make_temp_dir("npy");
    for (NpyDtype dtype : {NpyDtype::kFloat64, NpyDtype::kFloat32}) {
        write_npy_file(tmp + "/sample.npy", motion_to_npy(up), dtype);
        const Motion m = load_motion_file(tmp + "/sample.npy");
        EXPECT_FLOAT_EQ(m.fps, kTemosFps);
        EXPECT_EQ(m.provenance.source_frames, 153);
        EXPECT_DOUBLE_EQ(m.provenance.source_fps, 100.0);
        EXPECT_EQ(m.label, "sample");
        expect_same(m, walk, 1e-3f);
    }
    // [T, 63] is the same motion flattened.
    NpyArray flat = motion_to_npy(up);
    flat.shape = {153, 63};
    write_npy_file(tmp + "/flat.npy", flat, NpyDtype::kFloat64);
    expect_same(load_motion_file(tmp + "/flat.npy"), walk, 1e-3f);
    // An explicit rate: a 12.5-fps array is kept as it is.
    ImportOptions options;
    options.npy_fps = kTemosFps;
    write_npy_file(tmp + "/native.npy", motion_to_npy(walk), NpyDtype::kFloat32);
    expect_same(load_motion_file(tmp + "/native.npy", options), walk, 1e-4f);
}

// Features [T, 64], normalised (official statistics) or not, give the canonicalised motion.
TEST(Import, NpyFeaturesNormalisedOrNot) {
    const Motion walk = synthetic_walk(30);
    const Motion canonical = canonicalise_motion(walk);
    const std::string tmp = test::make_temp_dir("features");
    Features f = motion_to_features(walk);
    write_npy_file(tmp + "/raw.npy", features_to_npy(f), NpyDtype::kFloat32);
    normalise_features(f);
    write_npy_file(tmp + "/norm.npy", features_to_npy(f), NpyDtype::kFloat32);
    const Motion raw = load_motion_file(tmp + "/raw.npy"), norm = load_motion_file(tmp + "/norm.npy");
    EXPECT_FLOAT_EQ(raw.fps, kTemosFps);
    EXPECT_EQ(raw.provenance.source_frames, 30);
    expect_same(raw, canonical, 0.01f);
    expect_same(norm, canonical, 0.05f);
}

// SMPL joints in metres (HumanML3D layout, 20 fps): mapped by motion/smpl.h, resampled.
TEST(Import, NpySmplJoints) {
    NpyArray a;
    const size_t T = 41;
    a.shape = {T, 22, 3};
    for (size_t t = 0; t < T; ++t)
        for (size_t j = 0; j < 22; ++j) {
            a.data.push_back(0.1 * static_cast<double>(j % 3) - 0.1);
            a.data.push_back(1.0 - 0.04 * static_cast<double>(j));
            a.data.push_back(0.05 * static_cast<double>(t));
        }
    const std::string tmp = test::make_temp_dir("smpl");
    write_npy_file(tmp + "/h3d.npy", a, NpyDtype::kFloat32);
    const Motion m = load_motion_file(tmp + "/h3d.npy");
    EXPECT_FLOAT_EQ(m.fps, kTemosFps);
    EXPECT_DOUBLE_EQ(m.provenance.source_fps, 20.0);
    EXPECT_EQ(m.frames(), 26);  // 40 / 20 s = 2 s -> 2 * 12.5 + 1
    // Pelvis (SMPL 0) at (-0.1, 1.0, z) m -> TEMOS (+0.1, 1.0, z) / 1.8 mm.
    EXPECT_NEAR(m.at(0, kRoot).x, 0.1f / 1.8e-3f, 1e-2);
    EXPECT_NEAR(m.at(0, kRoot).y, 1.0f / 1.8e-3f, 1e-2);
    EXPECT_NEAR(m.at(25, kRoot).z, 0.05f * 40.0f / 1.8e-3f, 0.05);
}

TEST(Import, KitFkeCsv) {
    const Motion walk = synthetic_walk(10);
    const Motion up = upsample_linear(walk, 8);
    std::string csv = "";
    for (int j = 0; j < kNumJoints; ++j)
        for (const char* a : {"_tx", "_ty", "_tz"}) csv += std::string(",") + joint_code(j) + a;
    csv += "\n";
    char buf[64];
    for (int t = 0; t < up.frames(); ++t) {
        csv += std::to_string(t);
        for (int j = 0; j < kNumJoints; ++j)
            for (int a = 0; a < 3; ++a) {
                std::snprintf(buf, sizeof buf, ",%.6f", up.at(t, j)[a]);
                csv += buf;
            }
        csv += "\n";
    }
    const std::string tmp = test::make_temp_dir("kit");
    write_file_atomically(tmp + "/00042_fke.csv", csv);
    const Motion m = load_motion_file(tmp + "/00042_fke.csv");
    EXPECT_EQ(m.label, "00042");
    EXPECT_EQ(m.provenance.source_frames, 73);
    expect_same(m, walk, 1e-3f);
}

TEST(Import, BadInputNamesTheFile) {
    const std::string tmp = test::make_temp_dir("bad");
    EXPECT_NE(error_of(tmp + "/nothing.bvh").find(tmp + "/nothing.bvh"), std::string::npos);
    write_file_atomically(tmp + "/m.txt", "hello");
    EXPECT_NE(error_of(tmp + "/m.txt").find("unsupported motion file '.txt'"), std::string::npos);
    write_file_atomically(tmp + "/noext", "hello");
    EXPECT_NE(error_of(tmp + "/noext").find("(no extension)"), std::string::npos);

    NpyArray a;
    a.shape = {4, 20, 3};
    a.data.assign(240, 1.0);
    write_npy_file(tmp + "/shape.npy", a, NpyDtype::kFloat32);
    const std::string shape = error_of(tmp + "/shape.npy");
    EXPECT_EQ(shape.rfind(tmp + "/shape.npy: NPY field 'shape': (4, 20, 3) is not a motion", 0), 0u) << shape;

    a.shape = {0, 21, 3};
    a.data.clear();
    write_npy_file(tmp + "/empty.npy", a, NpyDtype::kFloat64);
    EXPECT_NE(error_of(tmp + "/empty.npy").find("empty.npy"), std::string::npos);

    a.shape = {2, 21, 3};
    a.data.assign(126, 0.0);
    a.data[5] = std::nan("");
    write_npy_file(tmp + "/nan.npy", a, NpyDtype::kFloat64);
    EXPECT_NE(error_of(tmp + "/nan.npy").find("nan.npy"), std::string::npos);

    std::ofstream(tmp + "/junk.npy") << "not an npy file";
    EXPECT_NE(error_of(tmp + "/junk.npy").find("junk.npy"), std::string::npos);

    write_file_atomically(tmp + "/trunc.bvh", "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n");
    const std::string trunc = error_of(tmp + "/trunc.bvh");
    EXPECT_EQ(trunc.rfind(tmp + "/trunc.bvh:4:", 0), 0u) << trunc;
    // A valid BVH of an unknown skeleton.
    write_file_atomically(tmp + "/odd.bvh",
                          "HIERARCHY\nROOT Pelvis\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n}\n"
                          "MOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0\n");
    EXPECT_NE(error_of(tmp + "/odd.bvh").find("unknown BVH skeleton"), std::string::npos);
}

}  // namespace
}  // namespace tv

namespace tv {
namespace {

TEST(Import, WhichFileNamesAreMotionsAndTheirLabels) {
    EXPECT_TRUE(is_motion_file_name("clips/walk.bvh"));
    EXPECT_TRUE(is_motion_file_name("WALK.BVH"));
    EXPECT_TRUE(is_motion_file_name("a/b.npy"));
    EXPECT_TRUE(is_motion_file_name("00001_fke.csv"));
    EXPECT_FALSE(is_motion_file_name("00001_annotations.json"));
    EXPECT_FALSE(is_motion_file_name("table.csv"));
    EXPECT_FALSE(is_motion_file_name("notes.txt"));
    EXPECT_EQ(motion_file_label("clips/walk.bvh"), "walk");
    EXPECT_EQ(motion_file_label("kit/00001_fke.csv"), "00001");
    EXPECT_EQ(motion_file_label("x/run.NPY"), "run");
}

}  // namespace
}  // namespace tv
