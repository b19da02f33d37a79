// Tests of the KIT-ML fke CSV and annotation readers.
#include "motion/kit.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "motion/error.h"
#include "tests/test_support.h"

namespace tv {
namespace {

std::string header_line() {
    std::string h = "";  // pandas writes an unnamed index column
    for (int j = 0; j < kNumJoints; ++j)
        for (const char* a : {"_tx", "_ty", "_tz"}) h += std::string(",") + joint_code(j) + a;
    return h;
}

std::string row(int index, float base) {
    std::string r = std::to_string(index);
    for (int c = 0; c < 3 * kNumJoints; ++c) r += "," + std::to_string(base + c * 0.5f);
    return r;
}

std::string error_of(const std::string& text) {
    return test::input_error_of([&] { parse_kit_fke_csv(text, "00042_fke.csv"); });
}

TEST(Kit, ParsesAnFkeCsv) {
    const std::string text = header_line() + "\n" + row(0, 10.0f) + "\n" + row(1, 20.0f) + "\r\n" + row(2, -5.0f) + "\n\n";
    const Motion m = parse_kit_fke_csv(text, "00042_fke.csv");
    ASSERT_EQ(m.frames(), 3);
    EXPECT_EQ(m.fps, kKitFps);
    EXPECT_FLOAT_EQ(m.at(0, kRoot).x, 10.0f);
    EXPECT_FLOAT_EQ(m.at(0, kRoot).y, 10.5f);
    EXPECT_FLOAT_EQ(m.at(0, kRoot).z, 11.0f);
    EXPECT_FLOAT_EQ(m.at(1, kRF).z, 20.0f + 62 * 0.5f);
    EXPECT_FLOAT_EQ(m.at(2, kLS).x, -5.0f + 15 * 0.5f);
    // The header is optional.
    EXPECT_EQ(parse_kit_fke_csv(row(0, 1.0f) + "\n" + row(1, 2.0f), "x").frames(), 2);
}

TEST(Kit, RejectsBadRowsWithLineNumbers) {
    const std::string h = header_line() + "\n";
    std::string short_row = row(1, 0.0f);
    short_row = short_row.substr(0, short_row.rfind(','));
    std::string text_cell = row(2, 0.0f);
    text_cell.replace(text_cell.find(',') + 1, 1, "abc");
    std::string nan_cell = row(1, 0.0f);
    nan_cell.replace(nan_cell.rfind(',') + 1, std::string::npos, "nan");
    std::string renamed = header_line();
    renamed.replace(renamed.find("LK_ty"), 5, "XX_ty");

    EXPECT_NE(error_of(h + row(0, 0.0f) + "\n" + short_row + "\n").find("00042_fke.csv:3: expected 64 columns"),
              std::string::npos)
        << error_of(h + row(0, 0.0f) + "\n" + short_row + "\n");
    EXPECT_NE(error_of(h + row(0, 0.0f) + "\n" + row(1, 0.0f) + "\n" + text_cell).find("00042_fke.csv:4: column 2"),
              std::string::npos);
    EXPECT_NE(error_of(h + nan_cell).find("00042_fke.csv:2: column 64"), std::string::npos) << error_of(h + nan_cell);
    EXPECT_NE(error_of(row(0, 0.0f) + ",1.0").find(":1: expected 64 columns"), std::string::npos);
    EXPECT_NE(error_of(row(0, 0.0f) + ",1.0").find("found 65"), std::string::npos);
    EXPECT_NE(error_of(renamed + "\n" + row(0, 0.0f)).find(":1: header column"), std::string::npos);
    EXPECT_NE(error_of(renamed + "\n" + row(0, 0.0f)).find("'LK_ty'"), std::string::npos);
    EXPECT_NE(error_of(h).find("no frames"), std::string::npos);
    EXPECT_NE(error_of("").find("no frames"), std::string::npos);
}

TEST(Kit, AnnotationsAndFiles) {
    EXPECT_EQ(parse_kit_annotations("[\"a person walks forward\", \"someone walks\"]"),
              (std::vector<std::string>{"a person walks forward", "someone walks"}));
    EXPECT_TRUE(parse_kit_annotations("[]").empty());
    EXPECT_THROW(parse_kit_annotations("{\"a\": 1}", "x.json"), InputError);
    EXPECT_THROW(parse_kit_annotations("[1, 2]", "x.json"), InputError);
    EXPECT_THROW(parse_kit_annotations("[\"unterminated", "x.json"), InputError);
    EXPECT_EQ(kit_annotations_path_for("/d/00017_fke.csv"), "/d/00017_annotations.json");
    EXPECT_EQ(kit_annotations_path_for("/d/walk.csv"), "");

    const std::string dir = test::make_temp_dir("kit");
    {
        std::ofstream(dir + "/00017_fke.csv") << header_line() << "\n" << row(0, 1.0f) << "\n" << row(1, 2.0f) << "\n";
        std::ofstream(dir + "/00017_annotations.json") << "[\"a person waves\"]";
    }
    const Motion m = read_kit_fke_csv(dir + "/00017_fke.csv");
    EXPECT_EQ(m.frames(), 2);
    EXPECT_EQ(m.label, "00017");
    EXPECT_EQ(read_kit_annotations(kit_annotations_path_for(dir + "/00017_fke.csv")),
              std::vector<std::string>{"a person waves"});
    EXPECT_THROW(read_kit_fke_csv(dir + "/missing_fke.csv"), InputError);
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tv
