// Bounded random fuzzing of the BVH and NPY readers (motion/bvh.h, motion/npy.h) and of the
// importer on top of them: valid inputs are mutated (bytes flipped, inserted, deleted, tokens
// replaced by hostile numbers, lines duplicated or dropped, truncation), seeded so that failures
// reproduce. Every input must either parse or throw InputError; any other exception, a crash or a
// hang fails the suite. Each reader gets a fixed time budget (about 2 s) and a minimum number of cases.
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "motion/bvh.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/import.h"
#include "motion/npy.h"
#include "motion/retarget.h"
#include "tests/test_support.h"

namespace tv {
namespace {

constexpr double kBudgetSeconds = 2.0;
constexpr int kMinCases = 2000;

const char* kSeedBvh = R"(HIERARCHY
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
  JOINT Leg
  {
    OFFSET 2 -1 0
    CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation
  }
}
MOTION
Frames: 3
Frame Time: 0.0333333
1 2 3 0 0 0 0 0 0 2 -1 0 10 20 30
1 2 3 90 0 0 0 90 0 2 -1 0 -5 5 0
1.5 2.5 3.5 45 -45 10 1e2 -3.5e-1 0 2 -1 0 0 0 0
)";

const std::vector<std::string> kHostile = {
    "nan", "-inf", "inf", "1e999", "-1e-999", "1e308", "", "{", "}", "End", "Site", "JOINT", "ROOT", "MOTION",
    "Frames:", "Frame", "Time:", "CHANNELS", "OFFSET", "99999999999", "-1", "0", "6", "7", "Xrotation",
    "Wposition", "0x1p3", "+", "-", ".", "1.2.3", "\xff\xfe", "\n", "\r\n", "\t", std::string("\0", 1),
};

std::string mutate_text(std::string s, std::mt19937& rng) {
    std::uniform_int_distribution<int> op(0, 7);
    const int steps = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < steps && !s.empty(); ++k) {
        const size_t pos = rng() % s.size();
        switch (op(rng)) {
            case 0: s[pos] = static_cast<char>(rng() & 0xff); break;                          // flip a byte
            case 1: s.erase(pos, 1 + rng() % 8); break;                                         // delete a few
            case 2: s.insert(pos, 1, static_cast<char>(" \n{}-.e0123456789"[rng() % 17])); break;  // insert one
            case 3: s.resize(pos); break;                                                       // truncate
            case 4: {                                                                           // replace a token
                size_t a = s.find_last_of(" \t\n", pos);
                a = a == std::string::npos ? 0 : a + 1;
                size_t b = s.find_first_of(" \t\n", pos);
                if (b == std::string::npos) b = s.size();
                s.replace(a, b > a ? b - a : 0, kHostile[rng() % kHostile.size()]);
                break;
            }
            case 5: {                                                                           // duplicate a line
                size_t a = s.rfind('\n', pos);
                a = a == std::string::npos ? 0 : a + 1;
                size_t b = s.find('\n', pos);
                if (b == std::string::npos) b = s.size();
                s.insert(a, s.substr(a, b - a) + "\n");
                break;
            }
            case 6: {                                                                           // drop a line
                size_t a = s.rfind('\n', pos);
                a = a == std::string::npos ? 0 : a + 1;
                size_t b = s.find('\n', pos);
                s.erase(a, b == std::string::npos ? std::string::npos : b - a + 1);
                break;
            }
            default: s.insert(pos, kHostile[rng() % kHostile.size()] + " "); break;            // insert a token
        }
    }
    return s;
}

std::string mutate_bytes(std::string s, std::mt19937& rng) {
    const int steps = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < steps && !s.empty(); ++k) {
        const size_t pos = rng() % s.size();
        switch (rng() % 6) {
            case 0: s[pos] = static_cast<char>(rng() & 0xff); break;
            case 1: s[pos] = static_cast<char>(s[pos] ^ (1 << (rng() % 8))); break;
            case 2: s.erase(pos, 1 + rng() % 16); break;
            case 3: s.resize(pos); break;
            case 4: s.insert(pos, std::string(1 + rng() % 16, static_cast<char>(rng() & 0xff))); break;
            default: {  // rewrite a digit of the header (shape, version, lengths)
                const size_t h = std::min<size_t>(s.size(), 128);
                const size_t p = rng() % h;
                s[p] = "0123456789(),' :"[rng() % 16];
                break;
            }
        }
    }
    return s;
}

// Runs `body` on mutated inputs until the budget is spent; counts outcomes.
template <typename Body>
void fuzz(const char* what, unsigned seed, Body body) {
    std::mt19937 rng(seed);
    const auto start = std::chrono::steady_clock::now();
    int cases = 0, parsed = 0, rejected = 0;
    while (cases < kMinCases ||
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < kBudgetSeconds) {
        ++cases;
        try {
            body(rng);
            ++parsed;
        } catch (const InputError&) {
            ++rejected;
        } catch (const std::exception& e) {
            FAIL() << what << " case " << cases << " (seed " << seed << "): not an InputError: " << e.what();
        }
        if (cases > 2000000) break;
    }
    std::printf("%s: %d cases (%d parsed, %d rejected with InputError)\n", what, cases, parsed, rejected);
    EXPECT_GT(parsed, 0);  // the mutations must not all be fatal, or the fuzzing tests little
    EXPECT_GT(rejected, cases / 10);
}

TEST(ReadersFuzz, BvhReaderOnlyThrowsInputError) {
    fuzz("BVH", 1234u, [](std::mt19937& rng) {
        const std::string text = mutate_text(kSeedBvh, rng);
        const BvhMotion m = parse_bvh(text, "fuzz.bvh");
        const std::vector<glm::dvec3> p = bvh_world_positions(m);
        if (p.size() != m.joints.size() * static_cast<size_t>(m.frames)) throw std::logic_error("FK size");
    });
}

// The real skeletons too: mutations of a Bandai clip go through detection and retargeting.
TEST(ReadersFuzz, BvhImportOfRealSkeletonOnlyThrowsInputError) {
    const std::string dir = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(dir, "Bandai Namco dataset 1");
    std::string clip = read_file(dir + "/dataset-1_bow_normal_001.bvh");
    // Keep the hierarchy and a few frames so that each case is fast.
    size_t cut = clip.find("Frame Time:");
    for (int k = 0; k < 4 && cut != std::string::npos; ++k) cut = clip.find('\n', cut + 1);
    clip.resize(cut + 1);
    const size_t frames = clip.find("Frames:");
    clip.replace(frames, clip.find('\n', frames) - frames, "Frames: 3");
    ASSERT_NO_THROW(retarget_bvh(parse_bvh(clip, "seed.bvh"), bandai_namco_mapping()));
    fuzz("BVH import (Bandai)", 99u, [&](std::mt19937& rng) {
        const BvhMotion m = parse_bvh(mutate_text(clip, rng), "fuzz.bvh");
        retarget_bvh(m, detect_mapping_or_throw(m));
    });
}

TEST(ReadersFuzz, NpyReaderOnlyThrowsInputError) {
    std::vector<std::string> seeds;
    NpyArray joints;
    joints.shape = {3, 21, 3};
    for (int i = 0; i < 189; ++i) joints.data.push_back(0.5 * i);
    seeds.push_back(serialise_npy(joints, NpyDtype::kFloat64));
    seeds.push_back(serialise_npy(joints, NpyDtype::kFloat32));
    NpyArray feats;
    feats.shape = {2, 64};
    feats.data.assign(128, 1.25);
    seeds.push_back(serialise_npy(feats, NpyDtype::kFloat32));
    NpyArray smpl;
    smpl.shape = {2, 22, 3};
    smpl.data.assign(132, 0.1);
    seeds.push_back(serialise_npy(smpl, NpyDtype::kFloat64));
    fuzz("NPY", 4321u, [&](std::mt19937& rng) {
        const std::string bytes = mutate_bytes(seeds[rng() % seeds.size()], rng);
        const NpyArray a = parse_npy(bytes, "fuzz.npy");
        if (a.data.size() != a.size()) throw std::logic_error("NPY size");
        // What the importer does with a parsed array of each shape.
        const auto& s = a.shape;
        if (s.size() == 3 && s[1] == 21 && s[2] == 3) motion_from_npy(a, kKitFps, "fuzz.npy");
        else if (s.size() == 2 && s[1] == 64) features_from_npy(a, "fuzz.npy");
    });
}

// The JSON joint-mapping parser (user-written files): only InputError, naming the file.
TEST(ReadersFuzz, JointMappingParserOnlyThrowsInputError) {
    const std::string seed =
        R"({"base": "bandai-namco", "joints": {"root": "Hips", "BT": {"lerp": ["Chest", "Neck", 0.5]},)"
        R"( "LMrot": {"mrot": ["Foot_L", "Toes_L"]}, "RF": "Toes_R"}})";
    std::mt19937 rng(2024u);
    int parsed = 0, rejected = 0;
    for (int i = 0; i < 20000; ++i) {
        try {
            parse_joint_mapping_json(mutate_text(seed, rng), "fuzz.json");
            ++parsed;
        } catch (const InputError& e) {
            ++rejected;
            ASSERT_EQ(std::string(e.what()).rfind("fuzz.json: ", 0), 0u) << e.what();
        } catch (const std::exception& e) {
            FAIL() << "case " << i << ": not an InputError: " << e.what();
        }
    }
    std::printf("JSON mapping: 20000 cases (%d parsed, %d rejected)\n", parsed, rejected);
    EXPECT_GT(parsed, 0);
    EXPECT_GT(rejected, 0);
}

// The whole importer on mutated NPY files written to disk (dispatch, decimation, features inverse).
TEST(ReadersFuzz, NpyImportOnlyThrowsInputError) {
    NpyArray joints;
    joints.shape = {17, 21, 3};
    for (size_t i = 0; i < 17 * 63; ++i) joints.data.push_back(static_cast<double>(i % 97));
    const std::string seed = serialise_npy(joints, NpyDtype::kFloat32);
    const std::string path = test::make_temp_dir("npy-fuzz") + "/case.npy";
    std::mt19937 rng(777u);
    int cases = 0, rejected = 0;
    // Bounded by time as well: each case writes a file (atomically, so with an fsync).
    const auto start = std::chrono::steady_clock::now();
    for (; cases < 300 && (cases < 30 || std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
                                             kBudgetSeconds);
         ++cases) {
        write_file_atomically(path, mutate_bytes(seed, rng));
        try {
            load_motion_file(path);
        } catch (const InputError& e) {
            ++rejected;
            ASSERT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        } catch (const std::exception& e) {
            FAIL() << "case " << cases << ": not an InputError: " << e.what();
        }
    }
    std::printf("NPY import: %d files\n", cases);
    EXPECT_GT(rejected, 0);
}

}  // namespace
}  // namespace tv
