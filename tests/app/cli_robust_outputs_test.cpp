// All-or-nothing outputs (motion/output_transaction.h) seen from the command line: a request whose
// last output fails leaves the earlier ones unwritten; a full disk (a small tmpfs mounted in a
// private mount namespace) in the middle of several samples or frames leaves every existing file
// as it was and no temporaries; SIGTERM during --frames removes the frames written so far and the
// folder the run created. Exit 2 with the failing file named, or the signal's own status.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "motion/file_io.h"
#include "tests/app/cli_support.h"
#include "tests/test_support.h"

namespace fs = std::filesystem;

namespace tv {
namespace {

const std::string kBin = TEMOS_VIZ_BINARY;

class CliRobustOutputs : public ::testing::Test {
protected:
    void SetUp() override {
        dir = test::make_temp_dir("cli_robust_outputs");
        source = dir + "/walk.npy";
        std::string log;
        ASSERT_EQ(test::run_command(kBin + " --headless --text \"a person walks forward\" --seed 0 --duration 40f --export " +
                                        source, &log), 0) << log;
    }
    // Runs `script` (sh) with `mnt` on a tmpfs of `kib` KiB in a private mount namespace; "" when
    // this machine does not allow it.
    bool run_on_small_disk(const std::string& script, int kib, std::string* log) {
        const std::string probe = "unshare -rm sh -c 'mount -t tmpfs -o size=64k tmpfs /mnt' 2>&1";
        if (test::run_command(probe) != 0) return false;
        const std::string wrapped = "unshare -rm sh -c 'mount -t tmpfs -o size=" + std::to_string(kib) +
                                    "k tmpfs " + dir + "/disk && " + script + "'";
        fs::create_directories(dir + "/disk");
        test::run_command(wrapped, log);
        return true;
    }
    std::string dir, source;
};

TEST_F(CliRobustOutputs, ALateFailureWritesNoneOfTheOutputs) {
    { std::ofstream(dir + "/ok.npy") << "older file"; }
    std::string log;
    // The frame number is checked only when rendering, after the export has been written.
    EXPECT_EQ(test::run_command(kBin + " --headless --motion " + source + " --export " + dir + "/ok.npy --render " + dir +
                                    "/still.png --frame 9999", &log), 2) << log;
    EXPECT_NE(log.find("--frame 9999: out of range"), std::string::npos) << log;
    EXPECT_EQ(read_file(dir + "/ok.npy"), "older file");
    EXPECT_FALSE(fs::exists(dir + "/still.png"));
    EXPECT_EQ(test::listing(dir), "ok.npy\nwalk.npy\n");  // no temporaries
}

TEST_F(CliRobustOutputs, AFullDiskKeepsEveryExistingSampleAndLeavesNoTemporaries) {
    // Three BVH samples of about 30 KB each on a 64 KiB disk: the third does not fit.
    const std::string d = dir + "/disk";
    const std::string script = "echo older > " + d + "/x_0.bvh && " + kBin +
                               " --headless --motion " + source + " --motion " + source + " --motion " + source +
                               " --export " + d + "/x.bvh; echo rc=$?; ls -a " + d + "; cat " + d + "/x_0.bvh";
    std::string log;
    if (!run_on_small_disk(script, 64, &log)) GTEST_SKIP() << "skipped: cannot mount a tmpfs in a user namespace here";
    ASSERT_NE(log.find("rc=2"), std::string::npos) << log;
    EXPECT_NE(log.find(".bvh: write failed: No space left on device"), std::string::npos) << log;
    // After the run: the disk holds the old x_0.bvh, unchanged, and nothing else.
    EXPECT_EQ(log.substr(log.find("rc=2")), "rc=2\n.\n..\nx_0.bvh\nolder\n") << log;
}

TEST_F(CliRobustOutputs, AFullDiskDuringFramesLeavesNoFolder) {
    const std::string d = dir + "/disk";
    const std::string script = kBin + " --headless --motion " + source + " --size 320x180 --frames " + d +
                               "/frames; echo rc=$?; ls -a " + d;
    std::string log;
    if (!run_on_small_disk(script, 96, &log)) GTEST_SKIP() << "skipped: cannot mount a tmpfs in a user namespace here";
    ASSERT_NE(log.find("rc=2"), std::string::npos) << log;
    EXPECT_NE(log.find(".png: write failed: No space left on device"), std::string::npos) << log;
    EXPECT_EQ(log.substr(log.find("rc=2")), "rc=2\n.\n..\n") << "the frames folder must be gone:\n" << log;
}

TEST_F(CliRobustOutputs, SigtermDuringFramesRemovesWhatTheRunWrote) {
    const std::string frames = dir + "/frames";
    std::string log;
    // 200 frames of two bodies at 640x360 take several seconds; the signal comes after the first.
    const std::string longer = dir + "/walk200.npy";
    ASSERT_EQ(test::run_command(kBin + " --headless --text \"a person walks forward\" --duration 200f --export " + longer, &log), 0)
        << log;
    const std::string script = kBin + " --headless --motion " + longer + " --motion " + longer + " --size 640x360 --frames " +
                               frames + " & pid=$!; sleep 1.5; kill -TERM $pid; wait $pid; echo rc=$?";
    test::run_command("sh -c '" + script + "'", &log);
    EXPECT_NE(log.find("rc=143"), std::string::npos) << log;  // killed by SIGTERM, as without cleanup
    EXPECT_FALSE(fs::exists(frames)) << log;
    EXPECT_EQ(test::listing(dir), "walk.npy\nwalk200.npy\n");
}

}  // namespace
}  // namespace tv
