// cli_render_test.cpp: `temos-viz --headless ... --render/--frames/--video` end to end, run as a
// separate process without DISPLAY: a synthetic NPY motion always, a real Bandai Namco walk when
// TEMOS_VIZ_UNPACKED is set; bad requests exit 2 and leave nothing behind.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "motion/file_io.h"
#include "motion/npy.h"
#include "renderer/offscreen.h"
#include "renderer/synthetic_motion.h"
#include "tests/test_support.h"

namespace tv {
namespace {

namespace fs = std::filesystem;

std::string binary() { return std::string("env -u DISPLAY -u WAYLAND_DISPLAY '") + TEMOS_VIZ_BINARY + "'"; }

// A synthetic walk written as the official sampling output: [T,21,3] at 100 fps.
std::string write_walk_npy(const std::string& dir, int frames_100fps = 161) {
    SyntheticWalkParams p;
    p.fps = kKitFps;
    p.frames = frames_100fps;
    const std::string path = dir + "/walk.npy";
    write_npy_file(path, motion_to_npy(make_synthetic_walk(p)), NpyDtype::kFloat32);
    return path;
}

// Pixels clearly coloured (a skeleton chain), not the grey stage.
int saturated_pixels(const Image& image) {
    int n = 0;
    for (size_t i = 0; i + 2 < image.rgb.size(); i += 3) {
        const int r = image.rgb[i], g = image.rgb[i + 1], b = image.rgb[i + 2];
        if (std::max({r, g, b}) - std::min({r, g, b}) > 60) ++n;
    }
    return n;
}

void expect_good_png(const std::string& path, int width, int height) {
    ASSERT_TRUE(fs::exists(path)) << path;
    const Image image = decode_png(read_file(path), path);
    EXPECT_EQ(image.width, width);
    EXPECT_EQ(image.height, height);
    EXPECT_GT(saturated_pixels(image), 40) << "no skeleton visible in " << path;
}

// Nothing but `keep` in dir (no temporary or partial files).
void expect_only(const std::string& dir, const std::string& keep) {
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string(), keep) << "left behind: " << e.path();
}

TEST(CliRender, SyntheticNpyToPng) {
    const std::string dir = test::make_temp_dir("png");
    const std::string npy = write_walk_npy(dir);
    std::string out;
    const int rc = test::run_command(binary() + " --headless --motion " + npy + " --render " + dir + "/out.png --size 320x180 --verbose", &out);
    ASSERT_EQ(rc, 0) << out;
    EXPECT_NE(out.find("GL renderer: "), std::string::npos) << out;
    expect_good_png(dir + "/out.png", 320, 180);
}

TEST(CliRender, SequenceCamerasAndLayouts) {
    const std::string dir = test::make_temp_dir("variants");
    const std::string npy = write_walk_npy(dir);
    // Each run is a process start (a couple of seconds with LibTorch loaded): a few combinations.
    for (const std::string flags : {"--sequence 5 --layout row", "--camera follow --frame 3", "--camera orbit:120,30,5 --time 0.5"}) {
        std::string out;
        const std::string png = dir + "/v.png";
        fs::remove(png);
        const int rc = test::run_command(binary() + " --headless --motion " + npy + " --motion " + npy + " --render " + png +
                                             " --size 240x160 " + flags, &out);
        ASSERT_EQ(rc, 0) << flags << ": " << out;
        expect_good_png(png, 240, 160);
    }
}

TEST(CliRender, FramesDirectory) {
    const std::string dir = test::make_temp_dir("frames");
    const std::string npy = write_walk_npy(dir, 41);  // 6 frames at 12.5 fps
    std::string out;
    const int rc = test::run_command(binary() + " --headless --motion " + npy + " --frames " + dir + "/seq --size 160x90", &out);
    ASSERT_EQ(rc, 0) << out;
    const std::vector<std::string> pngs = test::list_files(dir + "/seq", ".png");
    ASSERT_EQ(pngs.size(), 6u) << out;
    EXPECT_EQ(fs::path(pngs.front()).filename().string(), "frame_00000.png");
    expect_good_png(pngs.back(), 160, 90);
}

TEST(CliRender, VideoNeedsFfmpeg) {
    const std::string dir = test::make_temp_dir("video");
    const std::string npy = write_walk_npy(dir, 41);
    std::string out;
    const int rc = test::run_command(binary() + " --headless --motion " + npy + " --video " + dir + "/out.mp4 --size 160x90", &out);
    if (test::run_command("command -v ffmpeg") != 0) {
        EXPECT_EQ(rc, 2) << out;
        EXPECT_NE(out.find("ffmpeg is not installed"), std::string::npos) << out;
        EXPECT_FALSE(fs::exists(dir + "/out.mp4"));
        // ffmpeg is not installed here, so the pipe is checked with a stand-in on PATH that
        // stores what it receives: exactly 6 frames of 160x90 RGB, then renamed to the target.
        const std::string bin = dir + "/bin";
        fs::create_directories(bin);
        write_file_atomically(bin + "/ffmpeg", "#!/bin/sh\nfor a; do last=$a; done\ncat > \"$last\"\n");
        fs::permissions(bin + "/ffmpeg", fs::perms::owner_all);
        const int rc2 = test::run_command("PATH='" + bin + "':$PATH " + binary() + " --headless --motion " + npy + " --video " +
                                          dir + "/out.mp4 --size 160x90", &out);
        ASSERT_EQ(rc2, 0) << out;
        EXPECT_EQ(fs::file_size(dir + "/out.mp4"), 6u * 160 * 90 * 3);
        for (const auto& e : fs::directory_iterator(dir)) {
            const std::string name = e.path().filename().string();
            EXPECT_TRUE(name == "walk.npy" || name == "out.mp4" || name == "bin") << "left behind: " << name;
        }
    } else {
        ASSERT_EQ(rc, 0) << out;
        EXPECT_GT(fs::file_size(dir + "/out.mp4"), 1000u);
    }
}

TEST(CliRender, BadRequestsExit2AndWriteNothing) {
    const std::string dir = test::make_temp_dir("bad");
    const std::string npy = write_walk_npy(dir);
    fs::create_directories(dir + "/adir.png");
    const std::string ok = " --headless --motion " + npy;
    const struct {
        std::string flags, message;
    } cases[] = {
        {" --render " + dir + "/missing/out.png", "missing"},
        {" --render " + dir + "/adir.png", "adir.png"},
        {" --render " + dir + "/out.jpg", ".png"},
        {" --render " + dir + "/out.png --size 0x0", "--size"},
        {" --render " + dir + "/out.png --frame 100000", "--frame 100000: out of range"},
        {" --render " + dir + "/out.png --time 999", "--time"},
        {" --render " + dir + "/out.png --camera dolly", "--camera"},
        {" --render " + dir + "/out.png --camera orbit:1,2", "--camera"},
        {" --frames " + dir + "/walk.npy", "--frames"},
    };
    for (const auto& c : cases) {
        std::string out;
        const int rc = test::run_command(binary() + ok + c.flags, &out);
        EXPECT_EQ(rc, 2) << c.flags << ": " << out;
        EXPECT_NE(out.find(c.message), std::string::npos) << c.flags << ": " << out;
        // One line, no partial output.
        EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
        EXPECT_FALSE(fs::exists(dir + "/out.png")) << c.flags;
    }
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        EXPECT_TRUE(name == "walk.npy" || name == "adir.png") << "left behind: " << name;
    }
}

TEST(CliRender, RealBandaiWalk) {
    const std::string data = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(data, "Bandai Namco Research Motiondataset 1");
    const std::string clip = data + "/dataset-1_walk_normal_001.bvh";
    ASSERT_TRUE(fs::exists(clip)) << clip;
    const std::string dir = test::make_temp_dir("bandai");
    std::string out;
    const int rc = test::run_command(binary() + " --headless --motion " + clip + " --render " + dir + "/walk.png", &out);
    ASSERT_EQ(rc, 0) << out;
    expect_good_png(dir + "/walk.png", 960, 540);
    expect_only(dir, "walk.png");
}

}  // namespace
}  // namespace tv
