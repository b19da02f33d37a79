// parity_test.cpp: the C++ TEMOS equals an independent PyTorch reference (ctest: model_parity).
//
// tools/temos_reference.py builds a random model of the OFFICIAL architecture (DistilBERT-sized)
// from torch.nn building blocks and saves it as a fake official release (Lightning-style
// last.ckpt with an unimportable pickled class, the statistics folder); the converter
// (tools/convert_temos_checkpoint.py) turns it into a bundle; we load that bundle and compare,
// for fixed texts, lengths and eps: token ids (exact), text mu/logvar (single and padded batch),
// eps of manual_seed(0), decoded features (one length, and per-sample lengths with padding), and
// the motion encoder's mu/logvar, all to 1e-4. Needs /usr/bin/python3 with torch
// (scripts/install-deps.sh installs python3-torch) and the real vocab.txt from TEMOS_VIZ_DATA;
// skips with a message otherwise.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>

#include "model/safetensors.h"
#include "model/temos.h"
#include "motion/features.h"
#include "tests/test_support.h"

namespace {

const char* kTexts[] = {"a person walks forward.", "someone jumps twice, then sits down", "A man kicks with his left leg!"};

struct Fixture {
    std::string dir, bundle, skip_reason;
    std::unique_ptr<tv::SafeTensors> ref;
};

Fixture& fixture() {
    static Fixture f = [] {
        Fixture fx;
        if (tv::test::run_command("/usr/bin/python3 -c 'import torch' >/dev/null 2>&1") != 0) {
            fx.skip_reason = "/usr/bin/python3 with torch (python3-torch) is not installed";
            return fx;
        }
        const std::string data = tv::test::shared_data_dir();
        const std::string vocab = data + "/fixtures/bert/vocab.txt";
        if (data.empty() || !std::ifstream(vocab).good()) {
            fx.skip_reason = "the real DistilBERT vocab.txt (TEMOS_VIZ_DATA/fixtures/bert) is not available";
            return fx;
        }
        fx.dir = tv::test::make_temp_dir("parity");
        const std::string src = TEMOS_VIZ_SOURCE_DIR;
        const std::string py = "/usr/bin/python3 ";
        const std::string run = fx.dir + "/release/pretrained_models/kit-mmm-xyz/3l49g7hv";
        std::string out;
        auto step = [&](const std::string& cmd) {
            if (tv::test::run_command(cmd, &out) != 0) {
                ADD_FAILURE() << "command failed: " << cmd << "\n" << out;
                return false;
            }
            return true;
        };
        if (!step(py + src + "/tools/temos_reference.py checkpoint --out " + fx.dir + "/release")) return fx;
        if (!step(py + src + "/tools/temos_reference.py reference --ckpt " + run + "/checkpoints/last.ckpt --vocab " +
                  vocab + " --out " + fx.dir + "/ref.safetensors"))
            return fx;
        fx.bundle = fx.dir + "/bundle";
        // TEMOS_VIZ_PARITY_CONVERTER: try another converter script (when debugging the converter).
        const char* conv_env = std::getenv("TEMOS_VIZ_PARITY_CONVERTER");
        const std::string converter = conv_env && *conv_env ? conv_env : src + "/tools/convert_temos_checkpoint.py";
        if (!step(py + converter + " --run " + run + " --stats " + fx.dir +
                  "/release/deps/transforms/joints2jfeats/rifke/kit-mmm-xyz --vocab " + vocab + " --out " + fx.bundle))
            return fx;
        fx.ref = std::make_unique<tv::SafeTensors>(tv::SafeTensors::load(fx.dir + "/ref.safetensors"));
        return fx;
    }();
    return f;
}

std::vector<float> ref_values(const std::string& name) {
    const auto& st = *fixture().ref;
    return st.to_float32(st.at(name));
}

double max_abs_diff(const std::vector<float>& a, const std::vector<float>& b, size_t offset = 0) {
    EXPECT_LE(a.size() + offset, b.size());
    double d = 0;
    for (size_t i = 0; i < a.size() && i + offset < b.size(); ++i) d = std::max(d, std::abs(double(a[i]) - b[i + offset]));
    return d;
}

std::vector<float> slice(const std::vector<float>& v, size_t begin, size_t n) {
    return std::vector<float>(v.begin() + static_cast<long>(begin), v.begin() + static_cast<long>(begin + n));
}

class Parity : public ::testing::Test {
protected:
    void SetUp() override {
        if (!fixture().skip_reason.empty()) GTEST_SKIP() << "skipped: " << fixture().skip_reason;
        ASSERT_TRUE(fixture().ref) << "reference generation or conversion failed (see above)";
        static std::unique_ptr<tv::Temos> m = tv::Temos::load(fixture().bundle);
        model = m.get();
    }
    tv::Temos* model = nullptr;
};

TEST_F(Parity, TokenIdsAndTextLatents) {
    for (int b = 0; b < 3; ++b) {
        const auto& st = *fixture().ref;
        auto ids = st.to_int64(st.at("text" + std::to_string(b) + ".ids"));
        auto tokens = model->tokenize(kTexts[b]);
        ASSERT_EQ(tokens.ids.size(), ids.size()) << kTexts[b];
        for (size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(tokens.ids[i], ids[i]) << kTexts[b] << " token " << i;
        auto enc = model->encode_text(kTexts[b]);
        const double dmu = max_abs_diff(enc.latent.mu, ref_values("text" + std::to_string(b) + ".mu"));
        const double dlv = max_abs_diff(enc.latent.logvar, ref_values("text" + std::to_string(b) + ".logvar"));
        std::printf("text %d: max |mu - ref| = %.3g, max |logvar - ref| = %.3g\n", b, dmu, dlv);
        EXPECT_LT(dmu, 1e-4);
        EXPECT_LT(dlv, 1e-4);
    }
}

TEST_F(Parity, PaddedTextBatch) {
    auto batch = model->encode_texts({kTexts[0], kTexts[1], kTexts[2]});
    auto mu = ref_values("batch.mu"), logvar = ref_values("batch.logvar");
    double d = 0;
    for (int b = 0; b < 3; ++b) {
        d = std::max(d, max_abs_diff(batch[b].latent.mu, mu, b * 256));
        d = std::max(d, max_abs_diff(batch[b].latent.logvar, logvar, b * 256));
    }
    std::printf("padded text batch: max diff %.3g\n", d);
    EXPECT_LT(d, 1e-4);
}

TEST_F(Parity, SeededEpsAndDecodedFeatures) {
    // eps: manual_seed(0) then randn([3, 256]), read back through sample_latents on N(0, I).
    tv::LatentGaussian unit;
    unit.mu.assign(256, 0.0f);
    unit.logvar.assign(256, 0.0f);
    unit.sigma.assign(256, 1.0f);
    tv::SampleOptions so;
    so.samples = 3;
    so.seed = 0;
    auto eps = model->sample_latents(unit, so);
    auto ref_eps = ref_values("eps");
    for (int i = 0; i < 3; ++i) EXPECT_LT(max_abs_diff(eps[i], ref_eps, i * 256), 1e-6) << "eps row " << i;

    // z = mu + sigma * eps of text 0, through our own encoder and sampler.
    auto enc = model->encode_text(kTexts[0]);
    auto z = model->sample_latents(enc.latent, so);
    auto ref_z = ref_values("z");
    for (int i = 0; i < 3; ++i) EXPECT_LT(max_abs_diff(z[i], ref_z, i * 256), 1e-4) << "z row " << i;

    // Decoding the reference z: one length (the fast inference path) ...
    std::vector<std::vector<float>> rz;
    for (int i = 0; i < 3; ++i) rz.push_back(slice(ref_z, i * 256, 256));
    auto feats = model->decode_features(rz, 60);
    auto ref_same = ref_values("decoded_same");
    double d = 0;
    for (int i = 0; i < 3; ++i) d = std::max(d, max_abs_diff(feats[i], ref_same, i * 60 * 64));
    std::printf("decoded features, 3 x 60 frames: max diff %.3g\n", d);
    EXPECT_LT(d, 1e-4);

    // ... and per-sample lengths in one padded batch (the general path with masks).
    const std::vector<int> lengths{60, 37, 100};
    auto padded = model->decode_features_padded(rz, lengths);
    auto ref_len = ref_values("decoded_lengths");
    double dp = 0, pad_max = 0;
    for (int i = 0; i < 3; ++i) {
        dp = std::max(dp, max_abs_diff(padded[i], ref_len, static_cast<size_t>(i) * 100 * 64));
        for (int t = lengths[i]; t < 100; ++t)
            for (int c = 0; c < 64; ++c) pad_max = std::max(pad_max, std::abs(double(ref_len[(i * 100 + t) * 64 + c])));
    }
    std::printf("decoded features, lengths 60/37/100: max diff %.3g\n", dp);
    EXPECT_LT(dp, 1e-4);
    EXPECT_EQ(pad_max, 0.0) << "the reference pads with zeros";

    // End to end: generate() == un-normalised + inverse features of the same decode.
    tv::GenerateOptions go;
    go.samples = 3;
    go.seed = 0;
    go.frames = 60;
    auto motions = model->generate(kTexts[0], go).motions;
    ASSERT_EQ(motions.size(), 3u);
    tv::FeatureStats stats;
    for (int c = 0; c < 64; ++c) {
        stats.mean[c] = model->config().features.mean[c];
        stats.std[c] = model->config().features.std[c];
    }
    double dj = 0;
    for (int i = 0; i < 3; ++i) {
        tv::Features f;
        f.frames = 60;
        f.values = slice(ref_same, static_cast<size_t>(i) * 60 * 64, 60 * 64);
        tv::unnormalise_features(f, stats);
        auto expected = tv::features_to_motion(f);
        ASSERT_EQ(motions[i].frames(), 60);
        for (size_t k = 0; k < expected.joints.size(); ++k)
            for (int a = 0; a < 3; ++a) dj = std::max(dj, double(std::abs(expected.joints[k][a] - motions[i].joints[k][a])));
    }
    std::printf("joints of generate() vs the reference features: max diff %.3g MMM units (mm)\n", dj);
    EXPECT_LT(dj, 0.5);
}

TEST_F(Parity, MotionEncoder) {
    auto feats = ref_values("motion.features");
    auto mu = ref_values("motion.mu"), logvar = ref_values("motion.logvar");
    const int lengths[] = {80, 45};
    double d = 0;
    for (int b = 0; b < 2; ++b) {
        auto g = model->encode_features(slice(feats, static_cast<size_t>(b) * 80 * 64, lengths[b] * 64), lengths[b]);
        d = std::max(d, max_abs_diff(g.mu, mu, b * 256));
        d = std::max(d, max_abs_diff(g.logvar, logvar, b * 256));
    }
    std::printf("motion encoder (reference batch padded to 80): max diff %.3g\n", d);
    EXPECT_LT(d, 1e-4);
}

TEST_F(Parity, Bf16TextEncoderStaysClose) {
    // Not the default: measure what storing DistilBERT's weights as bfloat16 costs in accuracy.
    tv::TemosParams p = tv::temos_default_params();
    p.bf16_text_encoder = true;
    auto bf = tv::Temos::load(fixture().bundle, p);
    double d = 0;
    for (int b = 0; b < 3; ++b) {
        auto enc = bf->encode_text(kTexts[b]);
        d = std::max(d, max_abs_diff(enc.latent.mu, ref_values("text" + std::to_string(b) + ".mu")));
    }
    std::printf("bf16 DistilBERT: max |mu - fp32 ref| = %.3g\n", d);
    EXPECT_LT(d, 0.1);
}

}  // namespace
