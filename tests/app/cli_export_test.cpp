// End-to-end tests of `temos-viz --headless --motion FILE --export OUT`: every export kind from the
// command line, the NPY layouts, and bad requests (exit 2, one-line message, nothing written).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "motion/bvh.h"
#include "motion/features.h"
#include "motion/file_io.h"
#include "motion/npy.h"
#include "tests/app/cli_support.h"
#include "tests/motion/synthetic_body.h"
#include "tests/test_support.h"

namespace tv {
namespace {

namespace fs = std::filesystem;

using test::kBinary;
using test::run_headless;
using test::write_official_clip;
const std::string kValidator = std::string(TEMOS_VIZ_SOURCE_DIR) + "/tests/gltf_validator";

bool validator_available() {
    return fs::exists(kValidator + "/node_modules/gltf-validator") && test::run_command("node --version") == 0;
}

void expect_valid_gltf(const std::string& file) {
    std::string out;
    EXPECT_EQ(test::run_command("node " + kValidator + "/validate.mjs " + file, &out), 0) << out;
    std::printf("%s", out.c_str());
}

class CliExport : public ::testing::Test {
protected:
    void SetUp() override {
        if (!fs::exists(kBinary)) GTEST_SKIP() << "skipped: " << kBinary << " not built";
        dir = test::make_temp_dir("cli");
        walk = test::synthetic_walk(30);
        clip = write_official_clip(dir, "walk.npy", walk);
        clip2 = write_official_clip(dir, "walk2.npy", test::synthetic_walk(30, 12.5f, -1.0f));
        clip_long = write_official_clip(dir, "long.npy", test::synthetic_walk(41));
    }
    std::string dir, clip, clip2, clip_long;
    Motion walk;
};

TEST_F(CliExport, NpyJointsAt100FpsLikeTheOfficialScripts) {
    std::string out;
    ASSERT_EQ(run_headless("--motion " + clip + " --export " + dir + "/out.npy", &out), 0) << out;
    const NpyArray a = read_npy_file(dir + "/out.npy");
    EXPECT_EQ(a.dtype, NpyDtype::kFloat64);
    ASSERT_EQ(a.shape, (std::vector<size_t>{29 * 8 + 1, 21, 3}));
    // Frame 8k is frame k of the 12.5-fps motion, in the TEMOS frame and MMM units (no transform).
    const NpyArray in = read_npy_file(clip);
    ASSERT_EQ(in.shape, a.shape);
    double max_diff = 0.0;
    for (size_t i = 0; i < a.data.size(); ++i) max_diff = std::max(max_diff, std::fabs(a.data[i] - in.data[i]));
    // The importer re-centres the first root above the origin; heights and shape are unchanged.
    const size_t lk = 12 * 3 + 1;  // frame 0, joint LK, y
    EXPECT_NEAR(a.data[lk], in.data[lk], 1e-3);
    std::printf("npy round trip through import: max |difference| %.4g units (includes re-centring)\n", max_diff);
}

TEST_F(CliExport, NpyStacksSamplesAndRefusesUnequalLengths) {
    std::string out;
    ASSERT_EQ(run_headless("--motion " + clip + " --motion " + clip2 + " --export " + dir + "/two.npy", &out), 0) << out;
    EXPECT_EQ(read_npy_file(dir + "/two.npy").shape, (std::vector<size_t>{2, 29 * 8 + 1, 21, 3}));
    EXPECT_EQ(run_headless("--motion " + clip + " --motion " + clip_long + " --export " + dir + "/bad.npy", &out), 2);
    EXPECT_NE(out.find("different lengths"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(dir + "/bad.npy"));
}

TEST_F(CliExport, NpyFeatures) {
    std::string out;
    ASSERT_EQ(run_headless("--motion " + clip + " --export " + dir + "/f.npy --features", &out), 0) << out;
    const NpyArray f = read_npy_file(dir + "/f.npy");
    EXPECT_EQ(f.dtype, NpyDtype::kFloat32);
    ASSERT_EQ(f.shape, (std::vector<size_t>{30, 64}));
    // Unnormalised: dim 0 is the root height above the floor in MMM units (~540 for a standing body).
    EXPECT_GT(f.data[0], 300.0);
    EXPECT_LT(f.data[0], 800.0);
    ASSERT_EQ(run_headless("--motion " + clip + " --motion " + clip2 + " --export " + dir + "/f2.npy --features", &out), 0) << out;
    EXPECT_EQ(read_npy_file(dir + "/f2.npy").shape, (std::vector<size_t>{2, 30, 64}));
}

TEST_F(CliExport, GltfKindsFromTheCommandLine) {
    std::string out;
    ASSERT_EQ(run_headless("--motion " + clip + " --export " + dir + "/a.glb", &out), 0) << out;
    EXPECT_NE(out.find("FK error"), std::string::npos) << out;
    ASSERT_EQ(run_headless("--motion " + clip + " --motion " + clip2 + " --export " + dir + "/b.gltf --exact --fps-out 24", &out), 0) << out;
    EXPECT_TRUE(fs::exists(dir + "/b.bin"));
    if (!validator_available()) GTEST_SKIP() << "skipped validation: run `cd tests/gltf_validator && npm ci`";
    expect_valid_gltf(dir + "/a.glb");
    expect_valid_gltf(dir + "/b.gltf");
}

TEST_F(CliExport, CleanFeetIsRecordedInTheGltfAndLeavesTheRestOfTheBody) {
    std::string out;
    ASSERT_EQ(run_headless("--motion " + clip + " --clean-feet --export " + dir + "/clean.gltf", &out), 0) << out;
    EXPECT_NE(out.find("clean-feet:"), std::string::npos) << out;
    EXPECT_NE(read_file(dir + "/clean.gltf").find("\"feet_cleaned\": true"), std::string::npos);
    ASSERT_EQ(run_headless("--motion " + clip + " --export " + dir + "/raw.gltf", &out), 0) << out;
    EXPECT_NE(read_file(dir + "/raw.gltf").find("\"feet_cleaned\": false"), std::string::npos);
    // The NPY of the cleaned motion differs from the raw one only in the leg joints below the hips.
    ASSERT_EQ(run_headless("--motion " + clip + " --clean-feet --export " + dir + "/clean.npy", &out), 0) << out;
    ASSERT_EQ(run_headless("--motion " + clip + " --export " + dir + "/raw.npy", &out), 0) << out;
    const NpyArray a = read_npy_file(dir + "/raw.npy"), b = read_npy_file(dir + "/clean.npy");
    ASSERT_EQ(a.shape, b.shape);
    const auto& ra = a.data;
    const auto& rb = b.data;
    for (size_t i = 0; i < ra.size(); ++i) {
        const int joint = static_cast<int>(i / 3 % kNumJoints);
        const bool lower_leg = joint == kLK || joint == kLA || joint == kLMrot || joint == kLF || joint == kRK ||
                               joint == kRA || joint == kRMrot || joint == kRF;
        if (!lower_leg) ASSERT_EQ(ra[i], rb[i]) << "joint " << joint;
    }
}

TEST_F(CliExport, BvhOnePerMotion) {
    std::string out;
    ASSERT_EQ(run_headless("--motion " + clip + " --export " + dir + "/one.bvh", &out), 0) << out;
    EXPECT_EQ(read_bvh(dir + "/one.bvh").frames, 30);
    ASSERT_EQ(run_headless("--motion " + clip + " --motion " + clip2 + " --export " + dir + "/s.bvh --fps-out 30 --exact", &out), 0) << out;
    EXPECT_NE(out.find("exact mode"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(dir + "/s.bvh"));
    EXPECT_NEAR(read_bvh(dir + "/s_0.bvh").fps(), 30.0, 1e-3);
    EXPECT_TRUE(fs::exists(dir + "/s_1.bvh"));
}

}  // namespace
}  // namespace tv
