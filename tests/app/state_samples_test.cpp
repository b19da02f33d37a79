// Sample list, prompt history and settings persistence: the bookkeeping behind the sample table,
// the history panel and what survives a restart.
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/state/prompt_history.h"
#include "app/state/sample_set.h"
#include "app/state/settings.h"
#include "tests/test_support.h"

namespace tv {
namespace {

Motion motion_of(int frames, const std::string& label) {
    Motion m = make_motion(frames, 12.5f);
    m.label = label;
    return m;
}

TEST(SampleSet, NewGenerationReplacesGeneratedAndKeepsImported) {
    SampleSet s;
    s.add(SampleOrigin::kImported, motion_of(30, "file"));
    s.replace(SampleOrigin::kGenerated, {motion_of(50, "a"), motion_of(60, "b"), motion_of(40, "c")}, {}, {7, 8, 9});
    ASSERT_EQ(s.size(), 4);
    EXPECT_EQ(s.count(SampleOrigin::kGenerated), 3);
    EXPECT_EQ(s[1].seed, 7);
    s[2].visible = false;
    s.replace(SampleOrigin::kGenerated, {motion_of(20, "d")});
    ASSERT_EQ(s.size(), 2);
    EXPECT_EQ(s[0].motion.label, "file");
    EXPECT_EQ(s[1].motion.label, "d");
    EXPECT_TRUE(s[1].visible);
}

TEST(SampleSet, ReplacementStaysWhereTheOldSamplesWere) {
    SampleSet s;
    s.replace(SampleOrigin::kGenerated, {motion_of(10, "g1"), motion_of(10, "g2")});
    s.add(SampleOrigin::kImported, motion_of(10, "file"));
    s.replace(SampleOrigin::kGenerated, {motion_of(10, "n1")});
    ASSERT_EQ(s.size(), 2);
    EXPECT_EQ(s[0].motion.label, "n1");  // first slot: it keeps its colour (the palette is by index)
}

TEST(SampleSet, IdsAreUnique) {
    SampleSet s;
    std::vector<Motion> m;
    for (int i = 0; i < 16; ++i) m.push_back(motion_of(5, "x"));
    s.replace(SampleOrigin::kGenerated, m);
    for (int i = 0; i < s.size(); ++i)
        for (int j = i + 1; j < s.size(); ++j) EXPECT_NE(s[i].id, s[j].id);
}

TEST(SampleSet, VisibilitySelectionSoloAndLength) {
    SampleSet s;
    s.replace(SampleOrigin::kGenerated, {motion_of(50, "a"), motion_of(80, "b"), motion_of(20, "c")});
    EXPECT_EQ(s.max_visible_frames(), 80);
    s[1].visible = false;
    EXPECT_EQ(s.max_visible_frames(), 50);
    EXPECT_EQ(s.visible_indices(), (std::vector<int>{0, 2}));
    s.toggle_solo(2);
    EXPECT_EQ(s.visible_indices(), (std::vector<int>{2}));
    s.toggle_solo(2);
    EXPECT_EQ(s.visible_indices(), (std::vector<int>{0, 1, 2}));
    s[0].selected = false;
    EXPECT_EQ(s.selected_indices(), (std::vector<int>{1, 2}));
    s.remove(1);
    EXPECT_EQ(s.size(), 2);
    EXPECT_EQ(s[1].motion.label, "c");
    s.remove(7);  // out of range: ignored
    EXPECT_EQ(s.size(), 2);
}

TEST(PromptHistory, MostRecentFirstWithoutDuplicates) {
    PromptHistory h(3);
    h.push({"a person walks", 4.0, 3, 0, 1.0f, false});
    h.push({"a person jumps", 4.0, 3, 0, 1.0f, false});
    h.push({"  A Person   WALKS ", 6.0, 5, 2, 1.0f, false});
    ASSERT_EQ(h.size(), 2);
    EXPECT_EQ(h[0].text, "  A Person   WALKS ");
    EXPECT_EQ(h[0].samples, 5);  // the latest settings of the sentence win
    h.push({"x", 1, 1, 0, 1, false});
    h.push({"y", 1, 1, 0, 1, false});
    ASSERT_EQ(h.size(), 3);  // capacity
    EXPECT_EQ(h[0].text, "y");
    EXPECT_EQ(h[1].text, "x");  // the oldest sentence fell off
    h.push({"   ", 1, 1, 0, 1, false});
    EXPECT_EQ(h.size(), 3);
}

TEST(PromptHistory, JsonRoundTripSkipsBadEntries) {
    PromptHistory h;
    h.push({"a person kicks", 3.2, 4, 11, 0.5f, true});
    nlohmann::json j = h.to_json();
    j.push_back(42);
    j.push_back({{"text", 3}});
    PromptHistory back;
    back.from_json(j);
    ASSERT_EQ(back.size(), 1);
    EXPECT_EQ(back[0], h[0]);
}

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
