// Tests of the model bundle (model/bundle.h): config.json schema round trip, the field-naming
// errors, loading a bundle directory, and check_tensors' report.
#include "model/bundle.h"

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "motion/error.h"
#include "motion/file_io.h"
#include "tests/test_support.h"

namespace {

using nlohmann::json;

#define EXPECT_HAS(haystack, needle) \
    EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

tv::BundleConfig sample_config() {
    tv::BundleConfig c;
    c.provenance = "random weights (bundle_test)";
    c.text_encoder.files = {{"vocab", "vocab.txt"}};
    for (int i = 0; i < 64; ++i) {
        c.features.mean.push_back(0.1f * static_cast<float>(i) - 3.3f);
        c.features.std.push_back(1.0f / (1.0f + static_cast<float>(i)));
    }
    return c;
}

template <typename F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const tv::InputError& e) {
        return e.what();
    }
    return "(no InputError)";
}

// config.json text of sample_config() after `edit`.
std::string edited(const std::function<void(json&)>& edit) {
    json j = json::parse(tv::bundle_config_to_json(sample_config()));
    edit(j);
    return j.dump();
}

std::string parse_error(const std::function<void(json&)>& edit) {
    return error_of([&] { tv::parse_bundle_config(edited(edit), "b/config.json"); });
}

TEST(Bundle, ConfigRoundTripsExactly) {
    const tv::BundleConfig c = sample_config();
    const std::string text = tv::bundle_config_to_json(c);
    const tv::BundleConfig r = tv::parse_bundle_config(text, "mem");
    EXPECT_EQ(r.format_version, tv::kBundleFormatVersion);
    EXPECT_EQ(r.provenance, c.provenance);
    EXPECT_EQ(r.architecture.latent_dim, 256);
    EXPECT_EQ(r.architecture.ff_size, 1024);
    EXPECT_EQ(r.architecture.num_heads, 4);
    EXPECT_EQ(r.architecture.num_layers, 6);
    EXPECT_EQ(r.architecture.dropout, 0.1);
    EXPECT_EQ(r.architecture.activation, "gelu");
    EXPECT_EQ(r.architecture.decoder_queries, "positional");
    EXPECT_EQ(r.text_encoder.kind, tv::TextEncoderKind::kDistilBert);
    EXPECT_EQ(r.text_encoder.distilbert.vocab_size, 30522);
    EXPECT_EQ(r.text_encoder.distilbert.layer_norm_eps, 1e-12);
    EXPECT_EQ(r.text_encoder.files, c.text_encoder.files);
    EXPECT_EQ(r.features.kind, "rifke");
    EXPECT_EQ(r.features.heading_mode, "official_knees_elbows");
    EXPECT_EQ(r.features.fps, 12.5);
    EXPECT_EQ(r.features.mean, c.features.mean); // bit-exact float32 through 9-digit decimals
    EXPECT_EQ(r.features.std, c.features.std);
    EXPECT_EQ(tv::bundle_config_to_json(r), text);
    EXPECT_NE(text.find("\"heading_mode\": \"official_knees_elbows\""), std::string::npos);

    tv::BundleConfig g = c;
    g.text_encoder.kind = tv::TextEncoderKind::kGlove;
    g.text_encoder.glove = {4000, 100};
    g.text_encoder.files = {{"words", "glove_words.txt"}};
    const tv::BundleConfig gr = tv::parse_bundle_config(tv::bundle_config_to_json(g), "mem");
    EXPECT_EQ(gr.text_encoder.kind, tv::TextEncoderKind::kGlove);
    EXPECT_EQ(gr.text_encoder.glove.vocab_size, 4000);
    EXPECT_EQ(gr.text_encoder.files[0].second, "glove_words.txt");

    tv::BundleConfig f = c;
    f.architecture.decoder_queries = "latent_film";
    EXPECT_EQ(tv::parse_bundle_config(tv::bundle_config_to_json(f), "mem").architecture.decoder_queries, "latent_film");
    f.architecture.decoder_queries = "latent_film_tempo";
    EXPECT_EQ(tv::parse_bundle_config(tv::bundle_config_to_json(f), "mem").architecture.decoder_queries,
              "latent_film_tempo");
    EXPECT_EQ(tv::parse_bundle_config(tv::bundle_config_to_json(f), "mem").architecture.decoder_tempo_range, 2.0);
    f.architecture.decoder_tempo_range = 5.0;
    const tv::BundleConfig wide = tv::parse_bundle_config(tv::bundle_config_to_json(f), "mem");
    EXPECT_EQ(wide.architecture.decoder_tempo_range, 5.0);
    // Tempo bundles written before the range existed have the range they were trained with, 2.
    const std::string old_tempo = [&] {
        json j = json::parse(tv::bundle_config_to_json(f));
        j["architecture"].erase("decoder_tempo_range");
        return j.dump();
    }();
    EXPECT_EQ(tv::parse_bundle_config(old_tempo, "mem").architecture.decoder_tempo_range, 2.0);
    // The text sigma scale is written when it is not 1, and read back.
    EXPECT_EQ(text.find("sampling"), std::string::npos);
    tv::BundleConfig scaled = c;
    scaled.sampling.text_sigma_scale = 1.3;
    EXPECT_EQ(tv::parse_bundle_config(tv::bundle_config_to_json(scaled), "mem").sampling.text_sigma_scale, 1.3);
    EXPECT_EQ(tv::parse_bundle_config(text, "mem").sampling.text_sigma_scale, 1.0);
    // Bundles written before the field existed have the release's decoder.
    EXPECT_EQ(tv::parse_bundle_config(edited([](json& j) { j["architecture"].erase("decoder_queries"); }), "m")
                  .architecture.decoder_queries,
              "positional");
}

TEST(Bundle, ConfigErrorsNameTheField) {
    EXPECT_HAS(parse_error([](json& j) { j["architecture"].erase("num_heads"); }),
               "b/config.json: field 'architecture.num_heads': missing");
    EXPECT_HAS(parse_error([](json& j) { j["architecture"]["num_layers"] = "six"; }),
               "field 'architecture.num_layers': must be an integer");
    EXPECT_HAS(parse_error([](json& j) { j["architecture"]["num_heads"] = 3; }),
               "field 'architecture.num_heads': 3 does not divide latent_dim 256");
    EXPECT_HAS(parse_error([](json& j) { j["architecture"]["latent_dim"] = 0; }),
               "field 'architecture.latent_dim': 0 is outside");
    EXPECT_HAS(parse_error([](json& j) { j["architecture"]["activation"] = "swish"; }),
               "field 'architecture.activation': \"swish\" is not one of \"gelu\", \"relu\"");
    EXPECT_HAS(parse_error([](json& j) { j["architecture"]["decoder_queries"] = "film"; }),
               "field 'architecture.decoder_queries': \"film\" is not one of \"positional\", \"latent_film\", "
               "\"latent_film_tempo\"");
    EXPECT_HAS(parse_error([](json& j) { j["architecture"]["decoder_tempo_range"] = 0.5; }),
               "field 'architecture.decoder_tempo_range': 0.500000 is outside");
    EXPECT_HAS(parse_error([](json& j) { j["architecture"]["dropout"] = 1.5; }),
               "field 'architecture.dropout'");
    EXPECT_HAS(parse_error([](json& j) { j["text_encoder"]["kind"] = "clip"; }),
               "field 'text_encoder.kind': \"clip\" is not one of");
    EXPECT_HAS(parse_error([](json& j) { j["text_encoder"].erase("distilbert"); }),
               "field 'text_encoder.distilbert': missing");
    EXPECT_HAS(parse_error([](json& j) { j["text_encoder"]["files"].erase("vocab"); }),
               "field 'text_encoder.files.vocab': missing");
    EXPECT_HAS(parse_error([](json& j) { j["text_encoder"]["files"]["vocab"] = "../vocab.txt"; }),
               "field 'text_encoder.files.vocab': \"../vocab.txt\" must be a plain file name");
    EXPECT_HAS(parse_error([](json& j) { j["features"]["kind"] = "smpl"; }), "field 'features.kind'");
    EXPECT_HAS(parse_error([](json& j) { j["features"]["heading_mode"] = "x"; }),
               "field 'features.heading_mode'");
    EXPECT_HAS(parse_error([](json& j) { j["features"]["fps"] = -1; }), "field 'features.fps'");
    EXPECT_HAS(parse_error([](json& j) { j["features"]["mean"].erase(0); }),
               "field 'features.mean': has 63 values, expected 64");
    EXPECT_HAS(parse_error([](json& j) { j["features"]["std"][17] = 0.0; }),
               "field 'features.std[17]'");
    EXPECT_HAS(parse_error([](json& j) { j["features"]["mean"][5] = "x"; }),
               "field 'features.mean[5]': must be a number");
    EXPECT_HAS(parse_error([](json& j) { j["features"]["mean"][5] = 1e300; }),
               "field 'features.mean[5]': not finite");
    EXPECT_HAS(parse_error([](json& j) { j["sampling"]["text_sigma_scale"] = 0; }),
               "field 'sampling.text_sigma_scale': 0.000000 is outside");
    EXPECT_HAS(parse_error([](json& j) { j["sampling"] = json::object(); }),
               "field 'sampling.text_sigma_scale': missing");
    EXPECT_HAS(parse_error([](json& j) { j["format_version"] = 99; }),
               "field 'format_version': 99 is newer than this program reads");
    EXPECT_HAS(parse_error([](json& j) { j["format"] = "something"; }), "field 'format'");
    EXPECT_HAS(parse_error([](json& j) { j["weights"] = "a/b.safetensors"; }), "field 'weights'");
    EXPECT_HAS(error_of([] { tv::parse_bundle_config("{oops", "b/config.json"); }),
               "b/config.json: not valid JSON");
    // unknown fields are ignored within a format version
    EXPECT_NO_THROW(tv::parse_bundle_config(edited([](json& j) { j["future_field"] = 1; }), "m"));
}

struct BundleDir {
    std::string dir;
    BundleDir() {
        dir = tv::test::make_temp_dir("bundle");
        tv::SafeTensorsWriter w;
        const float x[4] = {1, 2, 3, 4};
        w.add_f32("motiondecoder.final_layer.bias", {4}, x);
        w.add_f32("motiondecoder.final_layer.weight", {2, 2}, x);
        tv::write_bundle(dir, sample_config(), w);
        tv::write_file_atomically(dir + "/vocab.txt", "[PAD]\n[UNK]\n[CLS]\n[SEP]\n");
    }
};

TEST(Bundle, WriteThenLoad) {
    BundleDir b;
    const tv::ModelBundle m = tv::load_bundle(b.dir);
    EXPECT_EQ(m.dir, b.dir);
    EXPECT_EQ(m.config.provenance, "random weights (bundle_test)");
    EXPECT_EQ(m.weights.tensors().size(), 2u);
    EXPECT_EQ(m.file_for_role("vocab"), b.dir + "/vocab.txt");
    EXPECT_HAS(error_of([&] { m.file_for_role("glove"); }), "text_encoder.files.glove");
    EXPECT_EQ(m.weights.to_float32(m.weights.at("motiondecoder.final_layer.bias"))[3], 4.0f);
}

TEST(Bundle, LoadErrorsNameTheFile) {
    EXPECT_HAS(error_of([] { tv::load_bundle("/nonexistent/bundle"); }), "not a model bundle directory");
    {
        BundleDir b;
        std::remove((b.dir + "/config.json").c_str());
        EXPECT_HAS(error_of([&] { tv::load_bundle(b.dir); }), b.dir + "/config.json: missing");
    }
    {
        BundleDir b;
        std::remove((b.dir + "/vocab.txt").c_str());
        EXPECT_HAS(error_of([&] { tv::load_bundle(b.dir); }),
                   b.dir + "/vocab.txt: missing (config.json lists it as text_encoder.files.vocab)");
    }
    {
        BundleDir b;
        std::remove((b.dir + "/weights.safetensors").c_str());
        EXPECT_HAS(error_of([&] { tv::load_bundle(b.dir); }), b.dir + "/weights.safetensors: missing");
    }
    {
        BundleDir b;
        const std::string w = tv::read_file(b.dir + "/weights.safetensors");
        tv::write_file_atomically(b.dir + "/weights.safetensors", w.substr(0, w.size() - 3));
        EXPECT_HAS(error_of([&] { tv::load_bundle(b.dir); }),
                   b.dir + "/weights.safetensors: tensor 'motiondecoder.final_layer.weight'");
    }
    {
        BundleDir b;
        tv::write_file_atomically(b.dir + "/config.json", "{\"format\": \"temos-viz-bundle\"}");
        EXPECT_HAS(error_of([&] { tv::load_bundle(b.dir); }),
                   b.dir + "/config.json: field 'format_version': missing");
    }
}

TEST(Bundle, CheckTensorsReportsEveryProblem) {
    tv::SafeTensorsWriter w;
    const std::vector<float> x(256 * 64, 0.5f);
    w.add_f32("motionencoder.skel_embedding.weight", {256, 64}, x.data());
    w.add_f32("motionencoder.skel_embedding.bias", {255}, x.data());
    w.add_f32("motionencoder.mu_token", {256}, x.data());
    w.add_f32("stray.tensor", {3}, x.data());
    const std::vector<std::int64_t> ids = {0, 1};
    w.add_i64("textencoder.text_model.embeddings.position_ids", {1, 2}, ids.data());
    const tv::SafeTensors st = tv::SafeTensors::parse(w.serialize(), "m/weights.safetensors");

    std::vector<tv::TensorSpec> specs = {
        {"motionencoder.skel_embedding.weight", {256, 64}, tv::DType::kF32},
        {"motionencoder.skel_embedding.bias", {256}, tv::DType::kF32},
        {"motionencoder.mu_token", {256}, tv::DType::kF16},
        {"motionencoder.logvar_token", {256}, tv::DType::kF32},
    };
    const std::string msg = error_of([&] { tv::check_tensors(st, specs); });
    EXPECT_HAS(msg, "m/weights.safetensors: 5 tensor problems: ");
    EXPECT_HAS(msg, "tensor 'motionencoder.skel_embedding.bias' has shape [255], expected [256]");
    EXPECT_HAS(msg, "tensor 'motionencoder.mu_token' has dtype F32, expected F16");
    EXPECT_HAS(msg, "missing tensor 'motionencoder.logvar_token' [256] F32");
    EXPECT_HAS(msg, "unknown tensor 'stray.tensor' [3] (not part of the architecture)");
    EXPECT_HAS(msg, "unknown tensor 'textencoder.text_model.embeddings.position_ids'");

    tv::CheckTensorsOptions lax;
    lax.allow_float_conversion = true;
    lax.ignored_prefixes = {"stray.", "textencoder.text_model.embeddings.position_ids"};
    const std::string msg2 = error_of([&] { tv::check_tensors(st, specs, lax); });
    EXPECT_HAS(msg2, ": 2 tensor problems: ");

    specs[1].shape = {255};
    specs.pop_back();
    EXPECT_NO_THROW(tv::check_tensors(st, specs, lax));

    // many problems are summarised
    std::vector<tv::TensorSpec> many;
    for (int i = 0; i < 25; ++i) many.push_back({"missing." + std::to_string(i), {1}, tv::DType::kF32});
    const std::string msg3 = error_of([&] { tv::check_tensors(st, many, lax); });
    EXPECT_HAS(msg3, "28 tensor problems"); // 25 missing + the 3 file tensors now unknown
    EXPECT_HAS(msg3, "... and 18 more");
}

}  // namespace
