// Tests of the GloVe word table (model/glove.h): encoding and unknown words, the bundle files, the
// streaming reader of the wink-embeddings JSON (a synthetic file, and the real one when available).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "model/glove.h"
#include "model/safetensors.h"
#include "motion/error.h"
#include "tests/test_support.h"

namespace fs = std::filesystem;

namespace tv {
namespace {

GloveTable small_table() {
    std::vector<std::string> words = {"person", "walks", "forward", "left"};
    std::vector<float> v(words.size() * kGloveDim);
    for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(i % 97) * 0.01f - 0.3f;
    return GloveTable::from_vectors(words, v);
}

TEST(Glove, EncodeReportsUnknownWordsAndSkipsOneLetterWords) {
    const GloveTable t = small_table();
    const GloveEncoding e = t.encode("A person WALKS forward, glorpily to the left!");
    EXPECT_EQ(e.ids, (std::vector<int>{0, 1, 2, 3}));
    EXPECT_EQ(e.words, (std::vector<std::string>{"person", "walks", "forward", "left"}));
    EXPECT_EQ(e.unknown, (std::vector<std::string>{"glorpily", "to", "the"}));
    EXPECT_TRUE(t.encode("a i x").unknown.empty());
    EXPECT_THROW(t.encode_or_throw("zzz qqq"), InputError);
    EXPECT_THROW(t.encode_or_throw("   "), InputError);
    EXPECT_EQ(t.find("walks"), 1);
    EXPECT_EQ(t.find("run"), -1);
}

TEST(Glove, RejectsInconsistentTables) {
    EXPECT_THROW(GloveTable::from_vectors({"a", "a"}, std::vector<float>(200)), std::invalid_argument);
    EXPECT_THROW(GloveTable::from_vectors({"a"}, std::vector<float>(99)), std::invalid_argument);
    EXPECT_THROW(GloveTable::from_vectors({""}, std::vector<float>(100)), std::invalid_argument);
}

TEST(Glove, BundleFilesRoundTripAtFloat16) {
    const GloveTable t = small_table();
    const std::string dir = test::make_temp_dir("glove");
    t.save(dir);
    const GloveTable u = GloveTable::load(dir + "/" + kGloveVocabFile, dir + "/" + kGloveVectorsFile);
    ASSERT_EQ(u.words(), t.words());
    for (size_t i = 0; i < t.vectors().size(); ++i)
        EXPECT_NEAR(u.vectors()[i], t.vectors()[i], 1e-3 * std::abs(t.vectors()[i]) + 1e-6);
    // A vocabulary that disagrees with the vectors is refused, naming the file.
    { std::ofstream(dir + "/" + kGloveVocabFile) << "person\nwalks\n"; }
    try {
        GloveTable::load(dir + "/" + kGloveVocabFile, dir + "/" + kGloveVectorsFile);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(kGloveVectorsFile), std::string::npos) << e.what();
    }
}

TEST(Glove, ReadsTheWinkJsonLayout) {
    const std::string dir = test::make_temp_dir("wink");
    const std::string path = dir + "/w.json";
    auto vec = [](float base, int index) {
        std::string s = "[";
        for (int i = 0; i < kGloveDim; ++i) s += std::to_string(base + i * 0.001f) + ",";
        return s + "1.5," + std::to_string(index) + "]";
    };
    {
        std::ofstream f(path);
        f << "{\"precision\":8,\"l2NormIndex\":100,\"wordIndex\":101,\"size\":4,\"dimensions\":100,"
          << "\"words\":[\"the\",\",\",\"caf\\u00e9\",\"walks\"],\"vectors\":{\"the\":" << vec(0.1f, 0) << ",\",\":"
          << vec(0.2f, 1) << ",\"caf\\u00e9\":" << vec(0.3f, 2) << ",\"walks\":" << vec(-0.4f, 3)
          << "},\"unkVector\":[0,0]}";
    }
    std::vector<std::string> missing;
    const GloveTable t = GloveTable::from_wink_json(path, 2, {"walks", "zebra"}, &missing);
    EXPECT_EQ(t.words(), (std::vector<std::string>{"the", ",", "walks"}));
    EXPECT_EQ(missing, std::vector<std::string>{"zebra"});
    EXPECT_NEAR(t.vectors()[2 * kGloveDim + 10], -0.4f + 0.01f, 1e-3);
    const GloveTable all = GloveTable::from_wink_json(path, 10, {});
    EXPECT_EQ(all.find("caf\xc3\xa9"), 2);
    { std::ofstream(path) << "{\"words\":[\"the\"],\"vectors\":{\"the\":[1,2"; }
    EXPECT_THROW(GloveTable::from_wink_json(path, 10, {}), InputError);
}

TEST(Glove, SplitWords) {
    EXPECT_EQ(split_words("A person's LEFT-hand, waves!"),
              (std::vector<std::string>{"a", "person", "s", "left", "hand", "waves"}));
    EXPECT_EQ(split_words("  \t"), std::vector<std::string>{});
    EXPECT_EQ(split_words("caf\xc3\xa9 2x"), (std::vector<std::string>{"caf\xc3\xa9", "2x"}));
}

}  // namespace
}  // namespace tv
