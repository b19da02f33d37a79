// Tests of the --info summary (motion/motion_info.h): the fields, known values of the bounding box
// and height on constructed motions, and the figures on a real Bandai clip.
#include "motion/motion_info.h"

#include <cmath>

#include <gtest/gtest.h>

#include "motion/display_transform.h"
#include "motion/import.h"
#include "tests/motion/synthetic_body.h"
#include "tests/test_support.h"

namespace tv {
namespace {

// A static body: every joint at a height, heels/toes at `foot`, head (BUN) at `head`.
Motion standing(int frames, float foot, float head) {
    Motion m = make_motion(frames, kTemosFps);
    for (int t = 0; t < frames; ++t)
        for (int j = 0; j < kNumJoints; ++j) m.at(t, j) = glm::vec3(10.0f * (j % 3), 400.0f, 5.0f * t);
    for (int t = 0; t < frames; ++t) {
        for (int j : kFootJoints) m.at(t, j).y = foot;
        m.at(t, kBUN).y = head;
    }
    return m;
}

TEST(MotionInfo, HeightIsTheRestPoseHeadTop) {
    // The synthetic body (tests/motion/synthetic_body.h): BUN 1.57 m above the heels when straight,
    // whatever the frame does; the head ball adds its diameter.
    const Motion walk = test::synthetic_walk(20);
    EXPECT_NEAR(exported_height_m(walk), 1.57 + 2.0 * kDisplayHeadRadius, 1e-4);
    Motion crouch = walk;
    for (glm::vec3& p : crouch.joints) p.y *= 0.999f;  // still the same rest skeleton, to rounding
    EXPECT_NEAR(exported_height_m(crouch), exported_height_m(walk), 2e-3);
    EXPECT_EQ(exported_height_m(make_motion(0, kTemosFps)), 0.0);
    EXPECT_NE(format_motion_info(walk).find("height:        1.80 m"), std::string::npos) << format_motion_info(walk);
}

TEST(MotionInfo, FieldsAndBoundingBox) {
    Motion m = standing(26, 0.0f, 784.0f);
    m.label = "stand";
    m.provenance.source = "/data/stand.bvh";
    m.provenance.source_fps = 30.0;
    m.provenance.source_frames = 61;
    const std::string info = format_motion_info(m);
    EXPECT_EQ(info.rfind("stand\n", 0), 0u) << info;
    EXPECT_NE(info.find("source:        /data/stand.bvh"), std::string::npos) << info;
    EXPECT_NE(info.find("source frames: 61 at 30 fps = 2.033 s"), std::string::npos) << info;
    EXPECT_NE(info.find("frames:        26 at 12.5 fps"), std::string::npos) << info;
    EXPECT_NE(info.find("duration:      2.000 s"), std::string::npos) << info;
    EXPECT_NE(info.find("joints:        21"), std::string::npos) << info;
    // Display frame: x -> -x, 1.8 mm per unit. x in TEMOS spans 0..20 -> display -0.036..0;
    // y 0..784 -> 0..1.411; z 0..125 -> 0..0.225.
    EXPECT_NE(info.find("x -0.036 .. +0.000  y +0.000 .. +1.411  z +0.000 .. +0.225 m"), std::string::npos) << info;
    EXPECT_NE(info.find("foot skating:  0.000"), std::string::npos) << info;
    // Every value column starts at the same offset (aligned keys).
    size_t pos = info.find('\n') + 1, column = std::string::npos;
    while (pos < info.size()) {
        const size_t end = info.find('\n', pos);
        const std::string line = info.substr(pos, end - pos);
        const size_t value = line.find_first_not_of(' ', line.find(':') + 1);
        if (column == std::string::npos) column = value;
        EXPECT_EQ(value, column) << line;
        pos = end + 1;
    }
}

TEST(MotionInfo, SlidingFeetAreCounted) {
    Motion m = standing(20, 0.0f, 784.0f);
    // The left toe slides 40 units per frame on the floor in the second half.
    for (int t = 10; t < 20; ++t) m.at(t, kLF).x = 40.0f * (t - 9);
    const std::string info = format_motion_info(m);
    EXPECT_NE(info.find("foot skating:  0.500"), std::string::npos) << info;
}

TEST(MotionInfo, RealBandaiWalk) {
    const std::string dir = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(dir, "Bandai Namco dataset 1");
    const Motion m = load_motion_file(dir + "/dataset-1_walk_normal_001.bvh");
    const double height = exported_height_m(m);
    std::printf("Bandai walk_normal_001: height %.3f m as exported\n%s", height, format_motion_info(m).c_str());
    EXPECT_GT(height, 1.6);  // an adult
    EXPECT_LT(height, 1.8);
    EXPECT_NE(format_motion_info(m).find("source frames: 195 at 30 fps = 6.500 s"), std::string::npos);
}

}  // namespace
}  // namespace tv
