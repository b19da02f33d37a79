// The window's settings (app/state/settings.h): what survives a restart, and a broken or missing
// file never blocks the start.
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/state/settings.h"
#include "tests/test_support.h"

namespace tv {
namespace {

TEST(Settings, RoundTripThroughTheConfigFolder) {
    const std::string dir = test::make_temp_dir("settings") + "/cfg/temos-viz";
    GuiSettings s;
    s.request = {"a person waves", 5.6, 7, 1234, 0.8f, true};
    s.layout_row = true;
    s.speed = 0.5f;
    s.interp_spherical = true;
    s.interp_shared_eps = true;
    s.interp_b_file = true;
    s.interp_b = "/tmp/x.bvh";
    s.history.push(s.request);
    s.window_width = 1600;
    s.window_height = 900;
    save_settings(dir, s);
    std::string error;
    const GuiSettings back = load_settings(dir, &error);
    EXPECT_EQ(error, "");
    EXPECT_EQ(back.request, s.request);
    EXPECT_TRUE(back.layout_row);
    EXPECT_FLOAT_EQ(back.speed, 0.5f);
    EXPECT_TRUE(back.interp_spherical);
    EXPECT_TRUE(back.interp_shared_eps);
    EXPECT_TRUE(back.interp_b_file);
    EXPECT_EQ(back.interp_b, "/tmp/x.bvh");
    EXPECT_EQ(back.history.size(), 1);
    EXPECT_EQ(back.window_width, 1600);
    EXPECT_EQ(back.window_height, 900);
}

TEST(Settings, MissingFileGivesDefaultsAndBadFileSaysSo) {
    const std::string dir = test::make_temp_dir("settings_bad");
    std::string error;
    GuiSettings d = load_settings(dir + "/nope", &error);
    EXPECT_EQ(error, "");
    EXPECT_EQ(d.request.samples, GuiSettings{}.request.samples);
    std::ofstream(dir + "/settings.json") << "{ not json";
    d = load_settings(dir, &error);
    EXPECT_NE(error.find("settings.json"), std::string::npos);
    // Wrong types and out-of-range values: the field keeps its default or is clamped.
    d = settings_from_json(R"({"speed": 99, "layout_row": "yes", "request": {"text": "t", "samples": 400}})", &error);
    EXPECT_FLOAT_EQ(d.speed, 4.0f);
    EXPECT_FALSE(d.layout_row);
    EXPECT_EQ(d.request.samples, 16);
}

TEST(Settings, FolderFollowsXdgConfigHome) {
    const char* old = std::getenv("XDG_CONFIG_HOME");
    const std::string saved = old ? old : "";
    setenv("XDG_CONFIG_HOME", "/some/where", 1);
    EXPECT_EQ(settings_dir(), "/some/where/temos-viz");
    unsetenv("XDG_CONFIG_HOME");
    const char* home = std::getenv("HOME");
    const std::string saved_home = home ? home : "";
    setenv("HOME", "/home/u", 1);
    EXPECT_EQ(settings_dir(), "/home/u/.config/temos-viz");
    if (home) setenv("HOME", saved_home.c_str(), 1);
    if (old) setenv("XDG_CONFIG_HOME", saved.c_str(), 1);
}

}  // namespace
}  // namespace tv
