// End-to-end tests of `temos-viz --headless --motion FILE --info` (the import side of issue 2):
// on a real Bandai Namco walk the printed source duration equals the BVH header (Frames x Frame
// Time) and the exported height is an adult's, 1.6..1.8 m; bad motion files exit 2 with one line
// naming the file (and line), and nothing is written when an export was asked for.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>

#include <gtest/gtest.h>

#include "motion/bvh.h"
#include "motion/file_io.h"
#include "motion/npy.h"
#include "tests/app/cli_support.h"
#include "tests/test_support.h"

namespace tv {
namespace {

namespace fs = std::filesystem;

using test::kBinary;
using test::run_headless;

// Runs several invocations at once (each process start costs ~1.5 s of library loading, so the
// bad-input cases would otherwise dominate the suite's time). Returns {exit code, output} each.
std::vector<std::pair<int, std::string>> run_parallel(const std::vector<std::string>& args, const std::string& dir) {
    std::string script;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string base = dir + "/run" + std::to_string(i);
        script += "(" + kBinary + " --headless " + args[i] + " > " + base + ".out 2>&1; echo $? > " + base + ".rc) & ";
    }
    script += "wait";
    test::run_command(script);
    std::vector<std::pair<int, std::string>> results;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string base = dir + "/run" + std::to_string(i);
        std::string rc = fs::exists(base + ".rc") ? read_file(base + ".rc") : "-1";
        results.emplace_back(std::stoi(rc), fs::exists(base + ".out") ? read_file(base + ".out") : "");
    }
    return results;
}

class CliInfo : public ::testing::Test {
protected:
    void SetUp() override {
        if (!fs::exists(kBinary)) GTEST_SKIP() << "skipped: " << kBinary << " not built";
        dir = test::make_temp_dir("cli-info");
    }
    std::string dir;
};

double number_after(const std::string& text, const std::string& pattern) {
    std::smatch m;
    if (!std::regex_search(text, m, std::regex(pattern))) return NAN;
    return std::stod(m[1].str());
}

TEST_F(CliInfo, BandaiWalkDurationAndStature) {
    const std::string data = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(data, "Bandai Namco dataset 1");
    for (const char* clip : {"dataset-1_walk_normal_001.bvh", "dataset-1_walk_old_001.bvh"}) {
        SCOPED_TRACE(clip);
        const std::string path = data + "/" + clip;
        std::string out;
        ASSERT_EQ(run_headless("--motion " + path + " --info", &out), 0) << out;
        std::printf("%s", out.c_str());
        const BvhMotion header = read_bvh(path);
        // "source frames: 195 at 30 fps = 6.500 s"
        EXPECT_EQ(number_after(out, R"(source frames:\s+(\d+) at)"), header.frames) << out;
        EXPECT_NEAR(number_after(out, R"(source frames:.*= ([0-9.]+) s)"), header.frames * header.frame_time, 0.0005) << out;
        // The 12.5-fps motion covers the same time span, less than one output frame shorter.
        const double duration = number_after(out, R"(duration:\s+([0-9.]+) s)");
        EXPECT_LE(duration, (header.frames - 1) * header.frame_time + 1e-3) << out;
        EXPECT_GT(duration, (header.frames - 1) * header.frame_time - 0.08 - 1e-3) << out;
        EXPECT_EQ(number_after(out, R"(frames:\s+(\d+) at 12.5 fps)"),
                  std::floor((header.frames - 1) * header.frame_time * 12.5 + 1e-6) + 1) << out;
        const double height = number_after(out, R"(height:\s+([0-9.]+) m)");
        EXPECT_GE(height, 1.6) << out;
        EXPECT_LE(height, 1.8) << out;
        EXPECT_FALSE(std::isnan(number_after(out, R"(foot skating:\s+([0-9.]+))"))) << out;
        EXPECT_NE(out.find("joints:        21"), std::string::npos) << out;
    }
}

TEST_F(CliInfo, CmuClip) {
    const std::string data = test::shared_data_dir();
    TV_REQUIRE_DATA(data, "shared data (CMU fixtures)");
    std::string out;
    ASSERT_EQ(run_headless("--motion " + data + "/fixtures/cmu/131_02.bvh --info", &out), 0) << out;
    EXPECT_NE(out.find("source frames: 1247 at 120 fps = 10.392 s"), std::string::npos) << out;
    const double height = number_after(out, R"(height:\s+([0-9.]+) m)");
    EXPECT_GE(height, 1.6) << out;
    EXPECT_LE(height, 1.8) << out;
}

// --bvh-mapping FILE: a custom JSON joint mapping; its errors name the mapping file and field.
TEST_F(CliInfo, CustomBvhMapping) {
    const std::string data = test::shared_data_dir();
    TV_REQUIRE_DATA(data, "shared data (CMU fixtures)");
    const std::string clip = data + "/fixtures/cmu/131_02.bvh";
    write_file_atomically(dir + "/good.json", R"({"base": "cmu", "joints": {"root": "Hips"}})");
    write_file_atomically(dir + "/bad.json", R"({"base": "cmu", "joints": {"LK": "LeftKneeX"}})");
    write_file_atomically(dir + "/code.json", R"({"base": "cmu", "joints": {"Knee": "LeftKnee"}})");
    const auto r = run_parallel({"--motion " + clip + " --bvh-mapping " + dir + "/good.json --info",
                                 "--motion " + clip + " --bvh-mapping " + dir + "/bad.json --info",
                                 "--motion " + clip + " --bvh-mapping " + dir + "/code.json --info"},
                                dir);
    EXPECT_EQ(r[0].first, 0) << r[0].second;
    EXPECT_NE(r[0].second.find("source frames: 1247 at 120 fps"), std::string::npos) << r[0].second;
    EXPECT_EQ(r[1].first, 2) << r[1].second;
    EXPECT_NE(r[1].second.find(dir + "/bad.json: joints.LK: BVH joint 'LeftKneeX' not found"), std::string::npos)
        << r[1].second;
    EXPECT_EQ(r[2].first, 2) << r[2].second;
    EXPECT_NE(r[2].second.find(dir + "/code.json: joints.Knee: unknown MMM joint code"), std::string::npos) << r[2].second;
}

// Bad motion files: exit 2, a single line naming the file (and the line for BVH), and no output
// file left behind when --export was requested too. Every kind of malformed BVH has its message
// tested in tests/motion/bvh_test.cpp; here a few representatives go through the executable
// (each process start costs ~1.5 s of library loading).
TEST_F(CliInfo, BadInputExitsTwoAndWritesNothing) {
    const std::string header =
        "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n}\n";
    struct Case {
        const char* name;
        std::string content;
        std::string expect;  // part of the message after the path
    };
    const std::vector<Case> cases = {
        {"truncated.bvh", header + "MOTION\nFrames: 3\nFrame Time: 0.1\n1 2 3\n", ":10: file truncated"},
        {"count.bvh", header + "MOTION\nFrames: 1\nFrame Time: 0.1\n1 2\n", ":10: frame 1: expected 3 values"},
        {"nan.bvh", header + "MOTION\nFrames: 1\nFrame Time: 0.1\n1 NaN 3\n", ":10: value 2 of frame 1 is not finite"},
        {"skeleton.bvh", header + "MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3\n", ": unknown BVH skeleton"},
        {"shape.npy", "", ": NPY field 'shape'"},
    };
    std::vector<std::string> runs;
    for (const Case& c : cases) {
        const std::string path = dir + "/" + c.name;
        if (std::string(c.name) == "shape.npy") {
            NpyArray wrong;  // a valid float32 array of the wrong shape (5, 3)
            wrong.shape = {5, 3};
            wrong.data.assign(15, 1.0);
            write_npy_file(path, wrong, NpyDtype::kFloat32);
        } else {
            write_file_atomically(path, c.content);
        }
        runs.push_back("--motion " + path + " --info");
    }
    // With --export too: a BVH and an NPY failure; nothing may be written.
    const std::string exported_bvh = dir + "/out-bvh.npy", exported_npy = dir + "/out-npy.glb";
    runs.push_back("--motion " + dir + "/truncated.bvh --export " + exported_bvh);
    runs.push_back("--motion " + dir + "/shape.npy --export " + exported_npy);
    runs.push_back("--motion " + dir + "/missing.bvh --info");
    const auto results = run_parallel(runs, dir);
    for (size_t i = 0; i < cases.size(); ++i) {
        SCOPED_TRACE(cases[i].name);
        const auto& [rc, out] = results[i];
        EXPECT_EQ(rc, 2) << out;
        EXPECT_NE(out.find(dir + "/" + cases[i].name + cases[i].expect), std::string::npos) << out;
        EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    }
    for (size_t i = cases.size(); i < results.size(); ++i) {
        EXPECT_EQ(results[i].first, 2) << runs[i] << ": " << results[i].second;
        EXPECT_EQ(std::count(results[i].second.begin(), results[i].second.end(), '\n'), 1) << results[i].second;
    }
    EXPECT_NE(results[cases.size()].second.find(dir + "/truncated.bvh:10:"), std::string::npos) << results[cases.size()].second;
    EXPECT_FALSE(fs::exists(exported_bvh));
    EXPECT_FALSE(fs::exists(exported_npy));
    EXPECT_NE(results.back().second.find(dir + "/missing.bvh"), std::string::npos) << results.back().second;
}

}  // namespace
}  // namespace tv
