// The sample list (app/state/sample_set.h): the bookkeeping behind the sample table, the viewport
// and export.
#include <gtest/gtest.h>

#include "app/state/sample_set.h"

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

TEST(SampleSet, VersionCountsEveryChange) {
    SampleSet s;
    int v = s.version();
    s.replace(SampleOrigin::kGenerated, {motion_of(4, "a"), motion_of(4, "b")});
    EXPECT_GT(s.version(), v);
    v = s.version();
    s.add(SampleOrigin::kImported, motion_of(4, "c"));
    EXPECT_GT(s.version(), v);
    v = s.version();
    s.toggle_solo(0);
    EXPECT_GT(s.version(), v);
    v = s.version();
    s[1].visible = false;  // an edit through operator[] is announced by touch()
    s.touch();
    EXPECT_GT(s.version(), v);
    v = s.version();
    s.remove(0);
    EXPECT_GT(s.version(), v);
    v = s.version();
    EXPECT_EQ(s.count(SampleOrigin::kImported), 1);  // reading changes nothing
    EXPECT_EQ(s.version(), v);
}

}  // namespace
}  // namespace tv
