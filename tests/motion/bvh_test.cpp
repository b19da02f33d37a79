// Tests of the BVH reader and its forward kinematics (motion/bvh.h): known values on small
// hand-written files (channel orders, 3 vs 6 channels, End Sites), the real Bandai Namco and CMU
// headers, and one test per kind of malformed input (message names file and line).
#include "motion/bvh.h"

#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "motion/error.h"
#include "tests/test_support.h"

namespace tv {
namespace {

// A root with 6 channels, a child with 3, an End Site.
const char* kSimple = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Spine
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 0 5
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.04
1 2 3 0 0 0 0 0 0
1 2 3 90 0 0 0 90 0
)";

void expect_near(const glm::dvec3& a, const glm::dvec3& b, double tol = 1e-9) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

std::string message_of(const std::string& text) {
    return test::input_error_of([&] { parse_bvh(text, "bad.bvh"); });
}

TEST(Bvh, ParsesHierarchyAndHeader) {
    const BvhMotion m = parse_bvh(kSimple, "simple.bvh");
    ASSERT_EQ(m.joints.size(), 3u);
    EXPECT_EQ(m.joints[0].name, "Hips");
    EXPECT_EQ(m.joints[1].name, "Spine");
    EXPECT_EQ(m.joints[2].name, "Spine_End");
    EXPECT_TRUE(m.joints[2].end_site);
    EXPECT_EQ(m.joints[1].parent, 0);
    EXPECT_EQ(m.joints[2].parent, 1);
    EXPECT_EQ(m.joints[1].first_channel, 6);
    EXPECT_EQ(m.num_channels, 9);
    EXPECT_EQ(m.frames, 2);
    EXPECT_DOUBLE_EQ(m.frame_time, 0.04);
    EXPECT_NEAR(m.fps(), 25.0, 1e-12);
    EXPECT_NEAR(m.duration_seconds(), 0.08, 1e-12);
    EXPECT_EQ(m.find_joint("Spine"), 1);
    EXPECT_EQ(m.find_joint("Nope"), -1);
    EXPECT_EQ(m.joints[1].channels[0], BvhChannel::kZrotation);
}

TEST(Bvh, ForwardKinematicsKnownValues) {
    const BvhMotion m = parse_bvh(kSimple, "simple.bvh");
    const auto p = bvh_world_positions(m);
    ASSERT_EQ(p.size(), 6u);
    // Frame 0: rest pose translated by (1, 2, 3).
    expect_near(p[0], {1, 2, 3});
    expect_near(p[1], {1, 12, 3});
    expect_near(p[2], {1, 12, 8});
    // Frame 1: root Zrotation 90 sends the spine's +Y offset to -X; the spine's own Xrotation 90
    // then sends the End Site's +Z offset to -Y in the spine frame, i.e. to +X... composed:
    // world = Rz(90) * (Rx(90) * (0,0,5)) = Rz(90) * (0,-5,0) = (5,0,0).
    expect_near(p[3], {1, 2, 3});
    expect_near(p[4], {1 - 10, 2, 3});
    expect_near(p[5], {1 - 10 + 5, 2, 3});
}

// The same two rotations in the two channel orders give different results: rotations compose in
// the listed order (intrinsic), R = R_first * R_second.
TEST(Bvh, ChannelOrderIsIntrinsic) {
    auto tip = [](const std::string& order) {
        const std::string text = "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 3 " + order +
                                 "\n End Site\n {\n  OFFSET 0 10 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n90 90 0\n";
        const BvhMotion m = parse_bvh(text, "order.bvh");
        return bvh_world_positions(m)[1];
    };
    // Zrotation 90 then Xrotation 90: Rz * Rx * (0,10,0) = Rz * (0,0,10) = (0,0,10).
    expect_near(tip("Zrotation Xrotation Yrotation"), {0, 0, 10});
    // Xrotation 90 then Zrotation 90: Rx * Rz * (0,10,0) = Rx * (-10,0,0) = (-10,0,0).
    expect_near(tip("Xrotation Zrotation Yrotation"), {-10, 0, 0});
    // Yrotation 90 then Xrotation 90: Ry * Rx * (0,10,0) = Ry * (0,0,10) = (10,0,0).
    expect_near(tip("Yrotation Xrotation Zrotation"), {10, 0, 0});
}

// Position channels replace the OFFSET on their axis; joints without them use the OFFSET.
TEST(Bvh, PositionChannelsReplaceOffset) {
    const char* text = R"(HIERARCHY
ROOT Root
{
  OFFSET 100 100 100
  CHANNELS 6 Zposition Xposition Yposition Yrotation Xrotation Zrotation
  JOINT A
  {
    OFFSET 7 8 9
    CHANNELS 4 Yposition Xrotation Yrotation Zrotation
    JOINT B
    {
      OFFSET 0 0 2
      CHANNELS 3 Xrotation Yrotation Zrotation
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.0333333
3 1 2 0 0 0 50 0 0 0 0 0 0
)";
    const BvhMotion m = parse_bvh(text, "pos.bvh");
    const auto p = bvh_world_positions(m);
    expect_near(p[0], {1, 2, 3});            // Z X Y order of the values
    expect_near(p[1], {1 + 7, 2 + 50, 3 + 9});  // only Y replaced
    expect_near(p[2], {8, 52, 14});
}

TEST(Bvh, AcceptsCrlfBracesOnNameLineAndNamesWithSpaces) {
    std::string text =
        "HIERARCHY\r\nROOT My Root {\r\n\tOFFSET 0 0 0\r\n\tCHANNELS 3 Xposition Yposition Zposition\r\n"
        "\tEnd Site\r\n\t{\r\n\t\tOFFSET 1 0 0\r\n\t}\r\n}\r\nMOTION\r\nFrames:\t2\r\nFrame Time:\t0.01\r\n"
        "1 2 3\r\n\r\n4 5 6\r\n";
    const BvhMotion m = parse_bvh(text, "crlf.bvh");
    ASSERT_EQ(m.joints.size(), 2u);
    EXPECT_EQ(m.joints[0].name, "My Root");
    EXPECT_EQ(m.frames, 2);
    expect_near(bvh_world_positions(m)[3], {5, 5, 6});
}

TEST(Bvh, RealBandaiAndCmuHeaders) {
    const std::string data = test::shared_data_dir();
    TV_REQUIRE_DATA(data, "shared data (CMU fixture)");
    const BvhMotion cmu = read_bvh(data + "/fixtures/cmu/131_02.bvh");
    EXPECT_EQ(cmu.frames, 1247);
    EXPECT_NEAR(cmu.frame_time, 0.0083333, 1e-12);
    EXPECT_EQ(cmu.num_channels, 6 + 30 * 3);
    EXPECT_EQ(cmu.joints.size(), 38u);  // 31 joints + 7 End Sites
    EXPECT_EQ(cmu.joints[0].name, "Hips");
    // CMU rest pose: the left hip is at +X (a right-handed body facing +Z).
    const auto p = bvh_world_positions(cmu);
    EXPECT_GT(p[cmu.find_joint("LeftHip")].x, p[cmu.find_joint("RightHip")].x);

    const std::string bandai = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(bandai, "Bandai Namco dataset 1");
    const BvhMotion b = read_bvh(bandai + "/dataset-1_walk_normal_001.bvh");
    EXPECT_EQ(b.frames, 195);
    EXPECT_NEAR(b.frame_time, 0.0333333, 1e-12);
    EXPECT_EQ(b.num_channels, 22 * 6);
    EXPECT_EQ(b.joints.size(), 27u);  // 22 joints + 5 End Sites
    EXPECT_EQ(b.joints[0].name, "joint_Root");
    // Position channels repeat the offsets (Spine: 15.7357 0 0), so FK keeps the bone lengths.
    const auto q = bvh_world_positions(b);
    const int hips = b.find_joint("Hips"), spine = b.find_joint("Spine");
    for (int f : {0, 100, 194})
        EXPECT_NEAR(glm::length(q[f * 27 + spine] - q[f * 27 + hips]), 15.7357, 1e-3);
}

// Every kind of malformed input: an InputError whose message starts with "file:line:".
struct BadCase {
    const char* name;
    std::string text;
    const char* where;     // expected "bad.bvh:N:" prefix
    const char* contains;  // expected part of the message
};

std::string with_frames(const std::string& header, const std::string& frames) {
    return "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n End Site\n {\n  OFFSET 0 1 0\n }\n}\n" +
           header + frames;
}

TEST(Bvh, BadInputNamesFileAndLine) {
    const std::string motion = "MOTION\nFrames: 2\nFrame Time: 0.1\n";
    const std::vector<BadCase> cases = {
        {"truncated frames", with_frames(motion, "1 2 3\n"), "bad.bvh:14:", "truncated"},
        {"truncated hierarchy", "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 3 Xpos", "bad.bvh:5:", "unknown channel"},
        {"truncated in braces", "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 1 Xposition\n", "bad.bvh:5:", "truncated"},
        {"missing MOTION", with_frames("", ""), "bad.bvh:10:", "missing MOTION"},
        {"too few values", with_frames(motion, "1 2 3\n1 2\n"), "bad.bvh:15:", "expected 3 values"},
        {"too many values", with_frames(motion, "1 2 3 4\n1 2 3\n"), "bad.bvh:14:", "found 4"},
        {"non-numeric", with_frames(motion, "1 2 3\n1 x2 3\n"), "bad.bvh:15:", "not a number: 'x2'"},
        {"nan", with_frames(motion, "1 2 3\n1 nan 3\n"), "bad.bvh:15:", "not finite"},
        {"inf", with_frames(motion, "1 2 3\ninf 2 3\n"), "bad.bvh:15:", "not finite"},
        {"overflow", with_frames(motion, "1 2 3\n1e999 2 3\n"), "bad.bvh:15:", "not finite"},
        {"zero frames", with_frames("MOTION\nFrames: 0\nFrame Time: 0.1\n", ""), "bad.bvh:12:", "zero frames"},
        {"extra frames", with_frames(motion, "1 2 3\n1 2 3\n1 2 3\n"), "bad.bvh:16:", "more frame lines"},
        {"bad frame time", with_frames("MOTION\nFrames: 1\nFrame Time: 0\n", "1 2 3\n"), "bad.bvh:13:", "Frame Time"},
        {"huge frame time", with_frames("MOTION\nFrames: 1\nFrame Time: 1e10\n", "1 2 3\n"), "bad.bvh:13:", "implausible"},
        {"tiny frame time", with_frames("MOTION\nFrames: 1\nFrame Time: 1e-300\n", "1 2 3\n"), "bad.bvh:13:", "implausible"},
        {"missing frame time", with_frames("MOTION\nFrames: 1\n", "1 2 3\n"), "bad.bvh:13:", "Frame Time"},
        {"missing Frames", with_frames("MOTION\n", ""), "bad.bvh:11:", "truncated"},
        {"unknown channel", "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Wrotation\n}\n" + motion,
         "bad.bvh:5:", "unknown channel 'Wrotation'"},
        {"duplicate channel", "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 2 Xrotation Xrotation\n}\n" + motion,
         "bad.bvh:5:", "twice"},
        {"channel count", "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 9 Xrotation\n}\n" + motion, "bad.bvh:5:",
         "channel count"},
        {"unclosed brace", "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n" + motion, "bad.bvh:6:",
         "unclosed '{' of joint 'R' (opened at line 2)"},
        {"unmatched brace", "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n}\n}\n" + motion, "bad.bvh:7:",
         "unmatched '}'"},
        {"missing open brace", "HIERARCHY\nROOT R\n OFFSET 0 0 0\n", "bad.bvh:3:", "expected '{'"},
        {"no offset", "HIERARCHY\nROOT R\n{\n CHANNELS 1 Xrotation\n}\n" + motion, "bad.bvh:5:", "no OFFSET"},
        {"offset not numeric", "HIERARCHY\nROOT R\n{\n OFFSET 0 a 0\n}\n" + motion, "bad.bvh:4:", "not a number"},
        {"joint outside root", "HIERARCHY\nJOINT R\n{\n}\n" + motion, "bad.bvh:2:", "outside any ROOT"},
        {"no HIERARCHY", "ROOT R\n", "bad.bvh:1:", "expected HIERARCHY"},
        {"empty file", "", "bad.bvh:", "HIERARCHY"},
        {"no channels", "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 0\n}\n" + motion, "bad.bvh:7:", "no channels"},
    };
    for (const BadCase& c : cases) {
        SCOPED_TRACE(c.name);
        const std::string msg = message_of(c.text);
        EXPECT_EQ(msg.rfind(c.where, 0), 0u) << msg;
        EXPECT_NE(msg.find(c.contains), std::string::npos) << msg;
    }
}

TEST(Bvh, MissingFileIsInputError) {
    EXPECT_THROW(read_bvh("/nonexistent/dir/x.bvh"), InputError);
}

// A deeply nested file must not recurse: 50k nested joints parse (or fail) without a stack overflow.
TEST(Bvh, DeepNestingDoesNotOverflow) {
    std::string text = "HIERARCHY\nROOT J\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
    const int depth = 50000;
    for (int i = 0; i < depth; ++i) text += "JOINT J" + std::to_string(i) + "\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
    for (int i = 0; i <= depth; ++i) text += "}\n";
    text += "MOTION\nFrames: 1\nFrame Time: 1\n";
    for (int i = 0; i <= depth; ++i) text += "0 ";
    text += "\n";
    const BvhMotion m = parse_bvh(text, "deep.bvh");
    EXPECT_EQ(m.joints.size(), static_cast<size_t>(depth + 1));
    EXPECT_EQ(bvh_world_positions(m).size(), static_cast<size_t>(depth + 1));
}

}  // namespace
}  // namespace tv
