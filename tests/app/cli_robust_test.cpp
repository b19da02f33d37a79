// Robustness of the command line against inputs and outputs that would lose data or hang: an export
// over its own source, a FIFO or a device given as a motion, an output path that is a symlink or a
// FIFO, a flag given twice, a frame number beyond int, a frame rate of 1e-300, frames written into
// a folder of older frames. Each must exit 2 with a message naming the
// file or flag, within seconds, and leave every existing file as it was.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "motion/file_io.h"
#include "tests/app/cli_support.h"
#include "tests/test_support.h"

namespace fs = std::filesystem;

namespace tv {
namespace {

// The CLI with a 30 s limit (tests/app/cli_support.h).
int run_cli(const std::string& args, std::string* log) { return test::run_cli_within(30, args, log); }

class CliRobust : public ::testing::Test {
protected:
    void SetUp() override {
        dir = test::make_temp_dir("cli_robust");
        source = dir + "/walk.bvh";
        std::string log;
        ASSERT_EQ(run_cli("--headless --text \"a person walks forward\" --seed 0 --duration 40f --export " + source,
                          &log),
                  0)
            << log;
        source_bytes = read_file(source);
        ASSERT_FALSE(source_bytes.empty());
    }
    std::string dir, source, source_bytes;
};

TEST_F(CliRobust, AnExportOverItsOwnSourceIsRefusedAndTheSourceKept) {
    std::string log;
    EXPECT_EQ(run_cli("--headless --motion " + source + " --export " + source, &log), 2) << log;
    EXPECT_NE(log.find("is also an input"), std::string::npos) << log;
    // Through a second name of the same file, too.
    fs::create_symlink(source, dir + "/alias.bvh");
    EXPECT_EQ(run_cli("--headless --motion " + dir + "/alias.bvh --render " + source, &log), 2) << log;
    EXPECT_EQ(read_file(source), source_bytes);
}

TEST_F(CliRobust, AFifoOrADeviceAsAMotionExitsTwoWithoutHanging) {
    std::string log;
    const std::string fifo = dir + "/pipe.bvh";
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(run_cli("--headless --motion " + fifo + " --info", &log), 2) << log;
    EXPECT_NE(log.find("pipe.bvh: is not a regular file"), std::string::npos) << log;
    // /dev/zero under a motion file's name: it would be read until memory runs out.
    fs::create_symlink("/dev/zero", dir + "/zero.npy");
    EXPECT_EQ(run_cli("--headless --motion " + dir + "/zero.npy --info", &log), 2) << log;
    EXPECT_NE(log.find("zero.npy: is not a regular file"), std::string::npos) << log;
}

TEST_F(CliRobust, AnOutputThatIsASymlinkOrAFifoIsRefusedAndLeftAlone) {
    std::string log;
    const std::string link = dir + "/link.bvh";
    fs::create_symlink(source, link);
    EXPECT_EQ(run_cli("--headless --text \"a person runs\" --export " + link, &log), 2) << log;
    EXPECT_NE(log.find("link.bvh: exists and is not a regular file"), std::string::npos) << log;
    EXPECT_TRUE(fs::is_symlink(link));
    EXPECT_EQ(read_file(source), source_bytes);
    const std::string fifo = dir + "/out.npy";
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(run_cli("--headless --motion " + source + " --export " + fifo, &log), 2) << log;
    EXPECT_NE(log.find("out.npy: exists and is not a regular file"), std::string::npos) << log;
    EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo);
}

TEST_F(CliRobust, AFlagGivenTwiceAndAFrameBeyondIntExitTwoNamingTheFlag) {
    std::string log;
    EXPECT_EQ(run_cli("--headless --motion " + source + " --export " + dir + "/a.npy --export " + dir + "/b.npy", &log),
              2)
        << log;
    EXPECT_NE(log.find("--export: given twice"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(dir + "/a.npy"));
    EXPECT_FALSE(fs::exists(dir + "/b.npy"));
    EXPECT_EQ(run_cli("--headless --motion " + source + " --frame 4294967296 --render " + dir + "/f.png", &log), 2)
        << log;
    EXPECT_NE(log.find("--frame: must be within"), std::string::npos) << log;
    EXPECT_EQ(run_cli("--headless --motion " + source + " --fps-out 1e-300 --export " + dir + "/slow.bvh", &log), 2)
        << log;
    EXPECT_NE(log.find("--fps-out: must be within 0.1..1000"), std::string::npos) << log;
    // Motions stay repeatable.
    EXPECT_EQ(run_cli("--headless --motion " + source + " --motion " + source + " --info", &log), 0) << log;
}

TEST_F(CliRobust, FramesIntoAFolderOfOlderFramesNeedOverwrite) {
    std::string log;
    const std::string frames = dir + "/frames";
    fs::create_directories(frames);
    { std::ofstream(frames + "/frame_00099.png") << "an older, longer run"; }
    const std::string render = "--headless --motion " + source + " --size 64x36 --frames " + frames;
    EXPECT_EQ(run_cli(render, &log), 2) << log;
    EXPECT_NE(log.find("is not empty"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(frames + "/frame_00000.png"));
    EXPECT_EQ(run_cli(render + " --overwrite", &log), 0) << log;
    EXPECT_TRUE(fs::exists(frames + "/frame_00000.png"));
}

}  // namespace
}  // namespace tv
