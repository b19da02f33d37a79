// The --gui-script parser (app/state/gui_script.h): each command becomes its ScriptOp with its
// argument, and a bad line is an InputError naming the file and the line, before a window opens.
#include <gtest/gtest.h>

#include "tests/test_support.h"

#include "app/state/gui_script.h"
#include "motion/error.h"

namespace tv {
namespace {

std::string error_of(const std::string& text) {
    return test::input_error_of([&] { parse_gui_script(text, "s.script"); });
}

TEST(GuiScript, CommandsBecomeTheirOpsWithArguments) {
    const std::vector<GuiScriptCommand> s = parse_gui_script(
        "# a comment\n"
        "size 800 600\n"
        "\n"
        "prompt   a person walks forward  \n"
        "wait\n"
        "wait 30\n"
        "interp_a_file /data/walk.bvh\n"
        "camera side\n"
        "quit\n",
        "s.script");
    ASSERT_EQ(s.size(), 7u);
    EXPECT_EQ(s[0].op, ScriptOp::kSize);
    EXPECT_EQ(s[0].arg, "800 600");
    EXPECT_EQ(s[0].line, 2);
    EXPECT_EQ(s[1].op, ScriptOp::kPrompt);
    EXPECT_EQ(s[1].arg, "a person walks forward");
    EXPECT_EQ(s[2].op, ScriptOp::kWait);
    EXPECT_EQ(s[2].arg, "");
    EXPECT_EQ(script_number(s[3]), 30.0);
    EXPECT_EQ(s[4].op, ScriptOp::kInterpAFile);
    EXPECT_EQ(s[5].op, ScriptOp::kCamera);
    EXPECT_EQ(s[6].op, ScriptOp::kQuit);
    EXPECT_EQ(s[6].line, 9);
}

TEST(GuiScript, BadLinesNameTheFileAndLine) {
    EXPECT_NE(error_of("prompt a\nfly away\n").find("s.script:2"), std::string::npos);
    EXPECT_NE(error_of("fly away\n").find("unknown command 'fly'"), std::string::npos);
    EXPECT_NE(error_of("generate now\n").find("takes no argument"), std::string::npos);
    EXPECT_NE(error_of("samples three\n").find("needs a number"), std::string::npos);
    EXPECT_NE(error_of("prompt\n").find("needs an argument"), std::string::npos);
    EXPECT_NE(error_of("size 64.5 100\n").find("whole numbers"), std::string::npos);
    EXPECT_NE(error_of("size 32 100\n").find("64..16384"), std::string::npos);
    EXPECT_NE(error_of("mean maybe\n").find("on|off"), std::string::npos);
    EXPECT_NE(error_of("camera up\n").find("front|side|top|auto|follow"), std::string::npos);
    EXPECT_NE(error_of("layout grid\n").find("overlay|row"), std::string::npos);
    EXPECT_EQ(error_of("frames 3\n"), "");
}

}  // namespace
}  // namespace tv
