// Tests of the training-set builder (train/dataset.h): the split rule, the cache, and the real
// Bandai Namco data when it is available (labels, lengths, statistics, mirrors).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "train/dataset.h"
#include "train/sentences.h"
#include "motion/error.h"
#include "tests/test_support.h"

namespace fs = std::filesystem;

namespace tv {
namespace {

std::string bandai_folder(int n) {
    const std::string data = test::bandai_data_dir(n);
    return data.empty() ? "" : fs::path(data).parent_path().string();
}

TEST(Dataset, SplitRuleIsEightyTenTen) {
    int counts[3] = {0, 0, 0};
    for (int r = 0; r < 1000; ++r) ++counts[static_cast<int>(split_for_rank(r))];
    EXPECT_EQ(counts[0], 800);
    EXPECT_EQ(counts[1], 100);
    EXPECT_EQ(counts[2], 100);
    // Small contents keep their first clips for training.
    EXPECT_EQ(split_for_rank(0), Split::kTrain);
    EXPECT_EQ(split_for_rank(1), Split::kTrain);
    EXPECT_EQ(split_for_rank(2), Split::kTrain);
    EXPECT_EQ(split_for_rank(3), Split::kTest);
    EXPECT_EQ(split_for_rank(7), Split::kVal);
    // The documented start value and one step of xor-multiply (pins the split of the shipped model).
    EXPECT_EQ(split_hash64(""), 1469598103934665603ULL);
    EXPECT_EQ(split_hash64("a"), (1469598103934665603ULL ^ 'a') * 1099511628211ULL);
}

TEST(Dataset, OversamplingRaisesRareContentsOnly) {
    MotionDataset ds;
    const auto add = [&](const std::string& content, int n) {
        for (int k = 0; k < n; ++k) {
            DatasetClip c;
            c.name = content + std::to_string(k);
            c.content = content;
            ds.clips.push_back(c);
        }
    };
    add("walk", 40);
    add("bow", 3);
    add("kick", 12);
    std::vector<int> all(ds.clips.size());
    for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    std::mt19937_64 rng(3);
    EXPECT_EQ(oversample_rare_contents(ds, all, 0, rng), all);
    const auto out = oversample_rare_contents(ds, all, 20, rng);
    std::map<std::string, int> count;
    std::map<int, int> times;
    for (int i : out) {
        count[ds.clips[i].content] += 1;
        times[i] += 1;
    }
    EXPECT_EQ(count["walk"], 40);  // above the minimum: each clip once
    EXPECT_EQ(count["bow"], 12);   // at most four times its 3 clips
    EXPECT_EQ(count["kick"], 20);
    for (int i = 40; i < 43; ++i) EXPECT_EQ(times[i], 4) << "every bow clip is repeated evenly";
    for (int i = 43; i < 55; ++i) EXPECT_GE(times[i], 1);
    for (int i = 43; i < 55; ++i) EXPECT_LE(times[i], 2);
    std::mt19937_64 other(99);
    EXPECT_EQ(oversample_rare_contents(ds, all, 20, other).size(), out.size());  // length independent of the rng
}

TEST(Dataset, RepeatContentsListsMatchingClipsSeveralTimes) {
    MotionDataset ds;
    for (const char* content : {"wave-left-hand", "walk", "wave-both-hands", "walk-back", "bow"}) {
        DatasetClip c;
        c.content = content;
        ds.clips.push_back(c);
    }
    const std::vector<int> all = {0, 1, 2, 3, 4};
    EXPECT_EQ(repeat_contents(ds, all, {}), all);
    EXPECT_EQ(repeat_contents(ds, all, {{"wave", 3}}), (std::vector<int>{0, 1, 2, 3, 4, 0, 0, 2, 2}));
    // "walk" is a prefix of "walk-back" too; a clip matching two prefixes takes the larger count.
    EXPECT_EQ(repeat_contents(ds, all, {{"walk", 2}, {"walk-back", 3}}), (std::vector<int>{0, 1, 2, 3, 4, 1, 3, 3}));
    EXPECT_EQ(repeat_contents(ds, {4, 1}, {{"bow", 1}}), (std::vector<int>{4, 1}));
}

TEST(Dataset, ParseSplitNamesTheFlag) {
    EXPECT_EQ(parse_split("val"), Split::kVal);
    try {
        parse_split("testing", "--split");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("--split"), std::string::npos);
    }
}

TEST(Dataset, RefusesFoldersWithoutBandaiData) {
    const std::string dir = test::make_temp_dir("empty");
    EXPECT_THROW(find_bandai_folders(dir), InputError);
    EXPECT_THROW(find_bandai_folders(dir + "/missing"), InputError);
    // A label index outside cfg/*.txt is an InputError naming the JSON file.
    fs::create_directories(dir + "/B/cfg");
    fs::create_directories(dir + "/B/data");
    { std::ofstream(dir + "/B/cfg/content_label.txt") << "dataset-9_walk\n"; }
    { std::ofstream(dir + "/B/cfg/style_label.txt") << "dataset-9_normal\n"; }
    { std::ofstream(dir + "/B/data/dataset-9_walk_normal_001.bvh") << "HIERARCHY\n"; }
    { std::ofstream(dir + "/B/data/dataset-9_walk_normal_001.json") << "{\"content\": 3, \"style\": 0}"; }
    EXPECT_EQ(find_bandai_folders(dir).size(), 1u);
    try {
        build_dataset(find_bandai_folders(dir));
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("dataset-9_walk_normal_001.json"), std::string::npos) << e.what();
    }
}

TEST(Dataset, BandaiOneBuildsAndCaches) {
    const std::string folder = bandai_folder(1);
    TV_REQUIRE_DATA(folder, "Bandai Namco dataset 1");
    const MotionDataset ds = build_dataset({folder});
    EXPECT_EQ(ds.clips.size(), 174u);
    std::map<std::string, std::set<Split>> splits_of;
    for (const auto& c : ds.clips) {
        EXPECT_EQ(c.dataset, 1);
        EXPECT_GE(c.features.frames, 10);
        EXPECT_LE(c.features.frames, 500);
        EXPECT_EQ(c.mirrored.frames, c.features.frames);
        EXPECT_NE(std::find(known_contents().begin(), known_contents().end(), c.content), known_contents().end());
        EXPECT_NE(std::find(known_styles().begin(), known_styles().end(), c.style), known_styles().end());
        splits_of[c.content].insert(c.split);
        // The heading change is wrapped into (-pi, pi] (no +-2 pi spikes of the release's unwrapped form).
        for (int t = 0; t < c.features.frames; ++t) {
            ASSERT_LE(std::abs(c.features.at(t, kFeatDTheta)), 3.1416f) << c.name << " frame " << t;
            ASSERT_LE(std::abs(c.mirrored.at(t, kFeatDTheta)), 3.1416f) << c.name << " frame " << t;
        }
        // The file name agrees with the JSON labels.
        EXPECT_EQ(c.name.rfind("dataset-1_" + c.content + "_" + c.style + "_", 0), 0u) << c.name;
    }
    for (const auto& [content, splits] : splits_of) EXPECT_TRUE(splits.count(Split::kTrain)) << content;
    EXPECT_TRUE(splits_of["walk"].count(Split::kTest));
    const auto test_n = ds.split_indices(Split::kTest).size(), val_n = ds.split_indices(Split::kVal).size();
    EXPECT_GT(test_n, 10u);
    EXPECT_GT(val_n, 5u);
    EXPECT_EQ(ds.split_indices(Split::kTrain).size() + test_n + val_n, 174u);
    // Statistics: finite, positive std; the left/right pooling makes centre-line x means vanish and
    // the root height is a standing adult's (about 540 MMM units).
    for (int d = 0; d < kNumFeatures; ++d) {
        EXPECT_TRUE(std::isfinite(ds.stats.mean[d]));
        EXPECT_GT(ds.stats.std[d], 0.0f) << d;
    }
    EXPECT_NEAR(ds.stats.mean[1], 0.0, 1e-3);  // BP x'
    EXPECT_LT(ds.stats.std[kFeatDTheta], 0.3f);  // real turning speeds, not 2 pi spikes
    EXPECT_GT(ds.stats.mean[0], 450);
    EXPECT_LT(ds.stats.mean[0], 620);
    // The mirror of a walk-left clip moves to the other side: its mean lateral velocity flips sign.
    for (const auto& c : ds.clips)
        if (c.content == "walk-left") {
            double v = 0, vm = 0;
            for (int t = 0; t < c.features.frames; ++t) v += c.features.at(t, kFeatVelX), vm += c.mirrored.at(t, kFeatVelX);
            EXPECT_LT(v * vm, 0.0) << c.name;
        }

    // Cache round trip, and staleness detection through the signature.
    const std::string dir = test::make_temp_dir("cache");
    const std::string cache = dir + "/ds.bin";
    save_dataset_cache(ds, cache);
    const MotionDataset back = load_dataset_cache(cache);
    ASSERT_EQ(back.clips.size(), ds.clips.size());
    EXPECT_EQ(back.signature, dataset_source_signature({folder}));
    for (size_t i = 0; i < ds.clips.size(); ++i) {
        EXPECT_EQ(back.clips[i].name, ds.clips[i].name);
        EXPECT_EQ(back.clips[i].split, ds.clips[i].split);
        EXPECT_EQ(back.clips[i].features.values, ds.clips[i].features.values);
        EXPECT_EQ(back.clips[i].mirrored.values, ds.clips[i].mirrored.values);
    }
    EXPECT_EQ(back.stats.mean, ds.stats.mean);
    std::vector<std::string> lines;
    const MotionDataset again = load_or_build_dataset(folder, cache, {}, [&](const std::string& s) { lines.push_back(s); });
    ASSERT_FALSE(lines.empty());
    EXPECT_NE(lines[0].find("loaded cache"), std::string::npos) << lines[0];
    // A truncated cache is refused with its path, and load_or_build falls back to building.
    {
        std::string bytes;
        { std::ifstream f(cache, std::ios::binary); bytes.assign(std::istreambuf_iterator<char>(f), {}); }
        std::ofstream(cache, std::ios::binary) << bytes.substr(0, bytes.size() - 100);
    }
    EXPECT_THROW(load_dataset_cache(cache), InputError);
    EXPECT_EQ(load_or_build_dataset(folder, cache, {}).clips.size(), 174u);
}

TEST(Dataset, CycleStartsOfWalksAreTheStridesWithTheLeftFootAhead) {
    const std::string folder = bandai_folder(1);
    TV_REQUIRE_DATA(folder, "Bandai Namco dataset 1");
    constexpr int kLeftZ = local_feature_dim(kLA) + 2, kRightZ = local_feature_dim(kRA) + 2;
    const MotionDataset ds = build_dataset({folder});
    int walks = 0;
    for (const auto& c : ds.clips) {
        const std::vector<int> starts = cycle_start_frames(c.features, c.content);
        if (c.content == "bow" || c.content == "respond") EXPECT_TRUE(starts.empty()) << c.name;
        if (c.content != "walk" || c.features.frames < 60) continue;
        ++walks;
        // One start per stride (left foot to left foot): the median gap between starts is 8 to 26
        // frames, 0.6 to 2.1 s (sad and proud walks are slow, single gaps vary more), and at every
        // start the left ankle leads the right one by 10 cm or more.
        ASSERT_GE(starts.size(), 3u) << c.name;
        EXPECT_GE(cycle_length_frames(starts), 8) << c.name;
        EXPECT_LE(cycle_length_frames(starts), 26) << c.name;
        for (int t : starts) EXPECT_GT(c.features.at(t, kLeftZ) - c.features.at(t, kRightZ), 100.0f) << c.name << " " << t;
    }
    EXPECT_GT(walks, 10);
}

TEST(Dataset, CycleStartsOfWavesAreTheWavingHandsOutermostFrames) {
    // The right wrist swings sideways (x') with a period of 8 frames and an amplitude of 100 units.
    Features f = make_features(40);
    constexpr int kRightWristX = local_feature_dim(kRW);
    for (int t = 0; t < f.frames; ++t) f.at(t, kRightWristX) = 300.0f + 100.0f * std::sin(2.0 * M_PI * (t - 2) / 8.0);
    EXPECT_EQ(cycle_start_frames(f, "wave-right-hand"), (std::vector<int>{4, 12, 20, 28, 36}));
    EXPECT_TRUE(cycle_start_frames(f, "wave-left-hand").empty());  // the left wrist does not move
    EXPECT_TRUE(cycle_start_frames(f, "bow").empty());
}

TEST(Dataset, CycleStartsOfGoodbyesFollowTheWristThatSwings) {
    // A goodbye names no hand: this one waves with the right, its mirror image with the left.
    Features bye = make_features(40);
    Features mirrored = make_features(40);
    constexpr int kRightWristX = local_feature_dim(kRW), kLeftWristX = local_feature_dim(kLW);
    for (int t = 0; t < bye.frames; ++t) {
        bye.at(t, kRightWristX) = 300.0f + 80.0f * std::sin(2.0 * M_PI * (t - 2) / 8.0);
        mirrored.at(t, kLeftWristX) = bye.at(t, kRightWristX);
    }
    EXPECT_EQ(cycle_start_frames(bye, "bye"), (std::vector<int>{4, 12, 20, 28, 36}));
    EXPECT_EQ(cycle_start_frames(mirrored, "byebye"), (std::vector<int>{4, 12, 20, 28, 36}));
}

TEST(Dataset, CycleStartsFindTheShortStridesOfSlowSidesteps) {
    // The sad and the timid ("not-confident") walks to the left part the feet by about 250 and 300
    // units forward; a 300-unit stride rule missed them, and a model trained without their cycle
    // glided on them (the motion path of the sad one moved its limbs at 0.02 of the clip's speed).
    const std::string folder = bandai_folder(1);
    TV_REQUIRE_DATA(folder, "Bandai Namco dataset 1");
    const MotionDataset ds = build_dataset({folder});
    int checked = 0;
    for (const auto& c : ds.clips) {
        if (c.name != "dataset-1_walk-left_sad_001" && c.name != "dataset-1_walk-left_not-confident_001") continue;
        const std::vector<int> starts = cycle_start_frames(c.features, c.content);
        ASSERT_GE(starts.size(), 3u) << c.name;
        // Their strides last 1.3-1.5 s (about 17 frames), and their feet wobble near the peak of
        // a stride: maxima 4-5 frames apart are one stride, not two.
        EXPECT_GE(cycle_length_frames(starts), 15) << c.name;
        EXPECT_LE(cycle_length_frames(starts), 19) << c.name;
        for (size_t k = 1; k < starts.size(); ++k) EXPECT_GE(starts[k] - starts[k - 1], 12) << c.name << " " << starts[k];
        ++checked;
    }
    EXPECT_EQ(checked, 2);
}

TEST(Dataset, CycleWarpedTimeGivesEveryCycleTheReferenceLength) {
    // Cycles of 10, 14 and 12 frames (median 12), a reference of 12 units per cycle.
    const std::vector<int> starts = {5, 15, 29, 41};
    const std::vector<float> w = cycle_warped_positions(starts, 5, 45, 12.0, 0.5, 2.0);
    ASSERT_EQ(w.size(), 45u);
    EXPECT_FLOAT_EQ(w[0], 0.0f);
    EXPECT_FLOAT_EQ(w[10], 12.0f);  // frame 15, the second start
    EXPECT_FLOAT_EQ(w[24], 24.0f);  // frame 29
    EXPECT_FLOAT_EQ(w[36], 36.0f);  // frame 41
    EXPECT_FLOAT_EQ(w[5], 6.0f);    // halfway through the 10-frame cycle
    EXPECT_FLOAT_EQ(w[17], 18.0f);  // halfway through the 14-frame one
    EXPECT_FLOAT_EQ(w[44], 36.0f + 8.0f);  // after the last start: the median rate, 1 unit per frame
    // A window from a later start counts from there (frame 29 is one cycle after frame 15); frames
    // before the first start run at the median rate (here 24 units per 12 frames).
    EXPECT_FLOAT_EQ(cycle_warped_positions(starts, 15, 20, 12.0, 0.5, 2.0)[14], 12.0f);
    EXPECT_FLOAT_EQ(cycle_warped_positions(starts, 0, 10, 24.0, 0.5, 2.0)[5], 10.0f);
    // A gap of about two median cycles (a start the detector missed) counts two cycles.
    EXPECT_FLOAT_EQ(cycle_warped_positions({0, 12, 36, 48}, 0, 49, 12.0, 0.5, 2.0)[36], 36.0f);
    // Each gap's rate stays in the tempo's range: a 5-frame cycle at reference 12 would need 2.4.
    EXPECT_FLOAT_EQ(cycle_warped_positions({0, 12, 17, 29}, 0, 30, 12.0, 0.5, 2.0)[5 + 12], 12.0f + 10.0f);
    // No warp without a cycle, or when the median cycle is beyond the tempo's reach.
    EXPECT_TRUE(cycle_warped_positions({4}, 4, 20, 12.0, 0.5, 2.0).empty());
    EXPECT_TRUE(cycle_warped_positions({0, 40, 80}, 0, 81, 12.0, 0.5, 2.0).empty());
}

}  // namespace
}  // namespace tv
