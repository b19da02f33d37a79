// Many motion files in one process: --motion DIR, --render-each, --export-each and
// --contact-sheet write one output per input (and one sheet); an input that fails is named, the
// others are still written, the exit code says so, and no temporary is left behind.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "motion/bvh.h"
#include "motion/file_io.h"
#include "renderer/offscreen.h"
#include "tests/app/cli_support.h"
#include "tests/motion/synthetic_body.h"

namespace fs = std::filesystem;

namespace tv {
namespace {

class CliBulk : public ::testing::Test {
protected:
    void SetUp() override {
        dir = test::make_temp_dir("cli_bulk");
        clips = dir + "/clips";
        fs::create_directories(clips);
        test::write_official_clip(clips, "set_walk_a.npy", test::synthetic_walk(30));
        test::write_official_clip(clips, "set_walk_b.npy", test::synthetic_walk(40, 12.5f, -1.0f));
        test::write_official_clip(clips, "set_walk_c.npy", test::synthetic_walk(20));
        std::ofstream(clips + "/notes.txt") << "not a motion\n";
    }
    std::string dir, clips;
};

TEST_F(CliBulk, EveryInputGetsItsOutputsAndTheSheetHasACellEach) {
    std::string log;
    ASSERT_EQ(test::run_headless("--motion " + clips + " --render-each " + dir + "/stills --export-each " + dir +
                                     "/bvh/{name}.bvh --contact-sheet " + dir + "/sheet.png --size 160x90",
                                 &log),
              0)
        << log;
    EXPECT_NE(log.find("bulk: 3 inputs"), std::string::npos) << log;
    EXPECT_NE(log.find("0 failed"), std::string::npos) << log;
    EXPECT_EQ(test::listing(dir + "/stills"), "set_walk_a.png\nset_walk_b.png\nset_walk_c.png\n");
    EXPECT_EQ(test::listing(dir + "/bvh"), "set_walk_a.bvh\nset_walk_b.bvh\nset_walk_c.bvh\n");
    const Image still = decode_png(read_file(dir + "/stills/set_walk_b.png"), "still");
    EXPECT_EQ(still.width, 160);
    EXPECT_EQ(still.height, 90);
    EXPECT_EQ(parse_bvh(read_file(dir + "/bvh/set_walk_b.bvh"), "b.bvh").frames, 40);
    // 3 cells: 2 columns x 2 rows of 160x90 with 2-pixel gaps.
    const Image sheet = decode_png(read_file(dir + "/sheet.png"), "sheet");
    EXPECT_EQ(sheet.width, 2 * 160 + 2);
    EXPECT_EQ(sheet.height, 2 * 90 + 2);
    // The empty fourth cell is the sheet's background; the first holds a body on the light stage.
    auto pixel = [&](int x, int y) { return sheet.rgb[(static_cast<size_t>(y) * sheet.width + x) * 3]; };
    EXPECT_EQ(pixel(162 + 80, 92 + 45), 48);
    EXPECT_GT(pixel(150, 10), 150);
}

TEST_F(CliBulk, AFolderIsItsMotionFilesInOrder) {
    std::string log;
    ASSERT_EQ(test::run_headless("--motion " + clips + " --info", &log), 0) << log;
    const size_t a = log.find("set_walk_a"), b = log.find("set_walk_b"), c = log.find("set_walk_c");
    ASSERT_NE(c, std::string::npos) << log;
    EXPECT_LT(a, b);
    EXPECT_LT(b, c);
    EXPECT_EQ(log.find("notes"), std::string::npos) << "not a motion file";
    fs::create_directories(dir + "/empty");
    EXPECT_EQ(test::run_headless("--motion " + dir + "/empty --info", &log), 2);
    EXPECT_NE(log.find("holds no motion files"), std::string::npos) << log;
}

TEST_F(CliBulk, ABadInputIsNamedAndTheOthersAreStillWritten) {
    std::ofstream(clips + "/set_broken.npy") << "this is no npy file";
    std::string log;
    EXPECT_EQ(test::run_headless("--motion " + clips + " --render-each " + dir + "/stills --contact-sheet " + dir +
                                     "/sheet.png",
                                 &log),
              2)
        << log;
    EXPECT_NE(log.find("set_broken.npy:"), std::string::npos) << log;
    EXPECT_NE(log.find("1 of 4 inputs failed"), std::string::npos) << log;
    EXPECT_EQ(test::listing(dir + "/stills"), "set_walk_a.png\nset_walk_b.png\nset_walk_c.png\n");
    EXPECT_TRUE(fs::exists(dir + "/sheet.png"));
    EXPECT_EQ(test::listing(dir), "clips\nsheet.png\nstills\n") << "no temporaries";
}

TEST_F(CliBulk, RequestsThatCannotWorkExitTwoAndWriteNothing) {
    fs::create_directories(dir + "/other");
    test::write_official_clip(dir + "/other", "set_walk_a.npy", test::synthetic_walk(10));
    std::string log;
    EXPECT_EQ(test::run_headless("--motion " + clips + " --motion " + dir + "/other --render-each " + dir + "/stills", &log), 2);
    EXPECT_NE(log.find("have the same name 'set_walk_a'"), std::string::npos) << log;
    EXPECT_EQ(test::run_headless("--motion " + clips + " --export-each " + dir + "/out.glb", &log), 2);
    EXPECT_NE(log.find("has no {name}"), std::string::npos) << log;
    EXPECT_EQ(test::run_headless("--motion " + clips + " --render-each " + dir + "/s --render " + dir + "/x.png", &log), 2);
    EXPECT_EQ(test::run_headless("--motion " + dir + "/stills --contact-sheet " + dir + "/s.png", &log), 2);
    EXPECT_EQ(test::run_headless("--motion " + clips + " --contact-sheet " + dir + "/s.jpg", &log), 2);
    EXPECT_NE(log.find("expected a .png"), std::string::npos) << log;
    EXPECT_EQ(test::run_headless("--motion " + clips + " --export-each " + clips + "/{name}.npy", &log), 2);
    EXPECT_NE(log.find("is also an input"), std::string::npos) << log;
    EXPECT_EQ(test::run_headless("--motion " + clips + " --export-each " + dir + "/{name}/m.glb", &log), 2);
    EXPECT_NE(log.find("only stand in the file name"), std::string::npos) << log;
    EXPECT_EQ(test::listing(dir), "clips\nother\n");
    EXPECT_EQ(test::listing(clips), "notes.txt\nset_walk_a.npy\nset_walk_b.npy\nset_walk_c.npy\n") << "the inputs are untouched";
}

}  // namespace
}  // namespace tv
