// Tests of the shipped default model (assets/default-model, issue 5): it is found without --model,
// loads through the inference API, reports unknown words, and its motions mean what the text says
// (walking travels, waving stays in place, running travels further than walking).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "model/default_model.h"
#include "model/temos.h"

namespace fs = std::filesystem;

namespace tv {
namespace {

// Mean distance on the ground plane between the first and last root positions, MMM units.
double mean_travel(Temos& model, const std::string& text) {
    GenerateOptions g;
    g.samples = 5;
    g.seed = 3;
    g.frames = 63;  // 5 s
    double sum = 0;
    const auto motions = model.generate(text, g).motions;
    for (const auto& m : motions) {
        const auto a = m.at(0, 0), b = m.at(m.frames() - 1, 0);
        sum += std::hypot(b.x - a.x, b.z - a.z);
    }
    return sum / motions.size();
}

TEST(DefaultModel, FoundLoadsAndMeansWhatItSays) {
    const std::string dir = default_model_dir();
    ASSERT_FALSE(dir.empty()) << "assets/default-model not found";
    EXPECT_EQ(fs::weakly_canonical(dir), fs::weakly_canonical(fs::path(TEMOS_VIZ_SOURCE_DIR) / "assets" / "default-model"));
    auto model = Temos::load(dir);
    EXPECT_EQ(model->config().text_encoder.kind, TextEncoderKind::kGlove);
    EXPECT_NE(model->config().provenance.find("Bandai Namco"), std::string::npos);
    // Its samples are drawn at 0.9 of the network's sigma (the smallest scale of 0.8..1.1 whose
    // validation diversity over 10 samples reaches 0.15 m); the scale is written out so that a
    // retrained bundle states its own.
    EXPECT_EQ(model->config().sampling.text_sigma_scale, 0.9);

    const TextTokens t = model->tokenize("A person zorblaxes forward");
    EXPECT_EQ(t.unknown_words, std::vector<std::string>{"zorblaxes"});
    EXPECT_EQ(t.tokens, (std::vector<std::string>{"person", "forward"}));

    const double walk = mean_travel(*model, "a person walks forward");
    const double run = mean_travel(*model, "a person runs forward");
    const double wave = mean_travel(*model, "a person waves the left hand");
    const double raise = mean_travel(*model, "someone raises both hands");
    // Real Bandai Namco walks cover about 670 units/s (3,300 in these 4.96 s), runs about 2,100 (3.1x).
    // The model walks at about the real speed (3,625) but its runs, asked for longer than their
    // clips last (3.2 s median), slow down and cover only 4,409, 1.22x its walk (the model card
    // lists that shortfall; the previous default model's 1.41x): at least 1.2x, as before the
    // default model whose runs reached only 1.03x (two of its five jogged).
    EXPECT_GT(walk, 2500.0);
    EXPECT_GT(run, 1.2 * walk);
    EXPECT_LT(wave, 600.0);
    EXPECT_LT(raise, 600.0);
}

TEST(DefaultModel, EnvironmentOverrideWins) {
    const std::string dir = default_model_dir();
    ASSERT_FALSE(dir.empty());
    setenv("TEMOS_VIZ_DEFAULT_MODEL", dir.c_str(), 1);
    EXPECT_EQ(default_model_dir(), dir);
    setenv("TEMOS_VIZ_DEFAULT_MODEL", "/nonexistent", 1);
    EXPECT_EQ(default_model_dir(), dir);  // a candidate without config.json is skipped
    unsetenv("TEMOS_VIZ_DEFAULT_MODEL");
}

}  // namespace
}  // namespace tv
