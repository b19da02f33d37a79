// End-to-end tests of refused exports: `temos-viz --headless --motion FILE --export OUT` with a bad
// extension, path, flag combination or motion must exit 2 with a one-line message and write nothing.
// (Separate from cli_export_test.cpp because every run of the binary costs a start-up.)
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "motion/file_io.h"
#include "tests/app/cli_support.h"
#include "tests/motion/synthetic_body.h"
#include "tests/test_support.h"

namespace tv {
namespace {

namespace fs = std::filesystem;

using test::kBinary;
using test::run_headless;
using test::write_official_clip;

class CliExportBad : public ::testing::Test {
protected:
    void SetUp() override {
        if (!fs::exists(kBinary)) GTEST_SKIP() << "skipped: " << kBinary << " not built";
        dir = test::make_temp_dir("cli");
        walk = test::synthetic_walk(30);
        clip = write_official_clip(dir, "walk.npy", walk);
    }
    std::string dir, clip;
    Motion walk;
};

TEST_F(CliExportBad, BadRequestsExitTwoAndWriteNothing) {
    const std::string bad = dir + "/bad";
    fs::create_directories(bad);
    // A zero-length bone in one frame (elbow on the wrist) and a motion with NaN.
    Motion zero = walk;
    zero.at(10, kLW) = zero.at(10, kLE);
    const std::string zero_clip = write_official_clip(dir, "zero.npy", zero);
    Motion nan = walk;
    nan.at(5, kRK).y = std::nanf("");
    const std::string nan_clip = write_official_clip(dir, "nan.npy", nan);
    struct Case {
        std::string args, message;
    };
    const std::vector<Case> cases = {
        {"--motion " + clip + " --export " + bad + "/x.fbx", "unknown extension"},
        // The extension is checked before the (missing) input is even read.
        {"--motion " + dir + "/missing.npy --export " + bad + "/x.fbx", "unknown extension"},
        {"--motion " + clip + " --export " + bad + "/no/such/dir/x.glb", "does not exist"},
        {"--motion " + clip + " --export " + bad, "directory"},
        {"--motion " + clip + " --export " + bad + "/x.glb --features", "--features"},
        {"--motion " + clip + " --export " + bad + "/x.npy --exact", "--exact"},
        {"--motion " + clip + " --export " + bad + "/x.npy --fps-out 30", "--fps-out"},
        {"--motion " + zero_clip + " --export " + bad + "/x.bvh", "zero-length bone"},
        {"--motion " + nan_clip + " --export " + bad + "/x.glb", "nan.npy"},
    };
    for (const Case& c : cases) {
        std::string out;
        EXPECT_EQ(run_headless(c.args, &out), 2) << c.args << "\n" << out;
        EXPECT_NE(out.find(c.message), std::string::npos) << c.args << "\n" << out;
        EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << "not a one-line message:\n" << out;
    }
    EXPECT_TRUE(fs::is_empty(bad)) << "a refused export left a file behind";
    // An unwritable directory (skipped as root, which can write anywhere).
    fs::create_directories(dir + "/ro");
    fs::permissions(dir + "/ro", fs::perms::owner_read | fs::perms::owner_exec);
    std::string out;
    if (test::run_command("touch " + dir + "/ro/probe") != 0) {
        EXPECT_EQ(run_headless("--motion " + clip + " --export " + dir + "/ro/x.glb", &out), 2) << out;
        EXPECT_NE(out.find("not writable"), std::string::npos) << out;
    }
    fs::remove(dir + "/ro/probe");
    fs::permissions(dir + "/ro", fs::perms::owner_all);
}

}  // namespace
}  // namespace tv
