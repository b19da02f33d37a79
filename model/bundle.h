// bundle.h: the model bundle, the on-disk form of a TEMOS model used by the whole project (no torch).
//
// Written by tools/convert_temos_checkpoint.py (official checkpoints), by training, and by the
// tests; read by the network loader (model/), the CLI and the GUI (which shows its provenance).
// A bundle is one directory:
//
//   config.json           format version, architecture sizes, text-encoder kind (+ its sizes),
//                         motion feature kind, heading mode, fps, mean/std of the features,
//                         provenance; the schema is `BundleConfig` below, every field checked.
//   weights.safetensors   every parameter under the official state_dict names (model/safetensors.h)
//   vocab.txt             the WordPiece vocabulary (text encoder kind "distilbert")
//   ...                   other kinds name their own files (TextEncoderConfig::files)
//
// The feature normalisation (mean/std, float32 [64]) lives in config.json ("features.mean",
// "features.std") so that a bundle states in one readable file what its numbers mean; floats are
// written with 9 significant digits, which round-trips float32 exactly.
//
// config.json (format_version 1), every field required unless marked optional:
//   { "format": "temos-viz-bundle", "format_version": 1, "provenance": "..." (optional),
//     "weights": "weights.safetensors",
//     "architecture": { "latent_dim": 256, "ff_size": 1024, "num_heads": 4, "num_layers": 6,
//                       "dropout": 0.1, "activation": "gelu", "nfeats": 64, "max_frames": 5000,
//                       "decoder_queries": "positional" },
//     "text_encoder": { "kind": "distilbert",
//                       "distilbert": { "vocab_size": 30522, "dim": 768, "num_layers": 6,
//                                       "num_heads": 12, "hidden_dim": 3072, "max_positions": 512,
//                                       "layer_norm_eps": 1e-12 },        (kind "distilbert")
//                       "glove": { "vocab_size": N, "dim": 100 },          (kind "glove")
//                       "files": { "vocab": "vocab.txt" } },
//     "features": { "kind": "rifke", "heading_mode": "official_knees_elbows", "fps": 12.5,
//                   "mean": [64 numbers], "std": [64 numbers] },
//     "texts": { "reference_sentences": [strings], "training_words": [strings] } (optional) }
//
// Loading checks: config fields (an InputError names "config.json: field 'architecture.num_heads'"),
// presence of the files, and, through check_tensors(), that the weights are exactly the tensors the
// architecture expects (names, shapes, dtypes; finiteness is checked by SafeTensors::load).
//
// Basic usage:
//   tv::ModelBundle b = tv::load_bundle("temos-kit");  // a converted official (DistilBERT) bundle
//   tv::check_tensors(b.weights, expected_specs_from_architecture(b.config));   // model/ provides
//   auto tok = tv::WordPieceTokenizer::from_vocab_file(b.file("vocab.txt"));
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "model/safetensors.h"

namespace tv {

// Bundles written by this version. Readers accept versions <= this and refuse newer ones.
constexpr int kBundleFormatVersion = 1;

// Sizes of the TEMOS transformer VAE (the defaults are the release's kit-mmm-xyz config).
struct ArchitectureConfig {
    int latent_dim = 256;
    int ff_size = 1024;
    int num_heads = 4;          // the release's config says 6 but that key is misspelt: 4 trained
    int num_layers = 6;
    double dropout = 0.1;
    std::string activation = "gelu"; // "gelu" (exact erf) or "relu"
    int nfeats = 64;            // motion feature width
    int max_frames = 5000;      // length of the positional-encoding buffers "pe"
    // What the decoder's time queries are: "positional" (the release: the sinusoidal encoding
    // alone, z reaches the frames only as the one memory token), "latent_film" (the encoding
    // scaled and shifted per channel by a linear map of z, see model/temos_net.h) or
    // "latent_film_tempo" (that, with the encoding taken at a tempo set by z). Optional in
    // config.json; absent means "positional".
    std::string decoder_queries = "positional";
    // With "latent_film_tempo": the tempo's range is 1/R..R (model/temos_net.h), R within
    // kDecoderTempoRangeMin..Max. Optional in config.json; absent means kDecoderTempoRangeDefault,
    // 2, the range of the bundles written before the field existed.
    static constexpr double kDecoderTempoRangeDefault = 2.0, kDecoderTempoRangeMin = 1.1, kDecoderTempoRangeMax = 64.0;
    double decoder_tempo_range = kDecoderTempoRangeDefault;
};

// The text encoder kind is an enumerated string in config.json ("distilbert", "glove").
enum class TextEncoderKind { kDistilBert, kGlove };
const char* text_encoder_kind_name(TextEncoderKind kind);

// DistilBERT (base, uncased) sizes.
struct DistilBertConfig {
    int vocab_size = 30522;
    int dim = 768;
    int num_layers = 6;
    int num_heads = 12;
    int hidden_dim = 3072;
    int max_positions = 512;
    double layer_norm_eps = 1e-12;
};

// GloVe word vectors (a frozen embedding table + the same TEMOS text head). Sizes only; the owner
// of the GloVe kind defines its files (TextEncoderConfig::files).
struct GloveConfig {
    int vocab_size = 0;
    int dim = 100;
};

struct TextEncoderConfig {
    TextEncoderKind kind = TextEncoderKind::kDistilBert;
    DistilBertConfig distilbert; // meaningful when kind == kDistilBert
    GloveConfig glove;           // meaningful when kind == kGlove
    // Kind-specific files of the bundle directory, by role ("vocab" -> "vocab.txt"). Each must
    // exist when the bundle is loaded. The distilbert kind requires the role "vocab".
    std::vector<std::pair<std::string, std::string>> files;
};

// How the motion features are defined (see motion/features.h).
struct FeatureConfig {
    std::string kind = "rifke";                       // the only kind so far
    std::string heading_mode = "official_knees_elbows"; // or "hips_shoulders" (the corrected one)
    double fps = 12.5;
    std::vector<float> mean; // [nfeats], finite
    std::vector<float> std;  // [nfeats], finite and > 0
};

// What a bundle knows of the sentences it was trained on (optional; written by temos-viz train):
// one typical sentence per action, which the window places on its latent map and offers as
// examples, and every word of the training sentences, so that the window can mark a prompt's
// words that training never used.
struct TextsConfig {
    std::vector<std::string> reference_sentences;
    std::vector<std::string> training_words;
};

// How the bundle's text distributions are sampled (optional; absent: as trained).
struct SamplingConfig {
    // Every text encoding's sigma is this many times the network's (logvar + 2 ln s), so that
    // `fact` 1 draws at this spread; motions are encoded as trained. A model whose samples of a
    // sentence spread less than wanted can be widened after training with a scale chosen on the
    // validation split (the default model: 1.3, diversity 0.112 -> 0.146 m there).
    double text_sigma_scale = 1.0;
};

struct BundleConfig {
    int format_version = kBundleFormatVersion;
    ArchitectureConfig architecture;
    TextEncoderConfig text_encoder;
    FeatureConfig features;
    // Free text: where the weights come from ("converted from kit-mmm-xyz/3l49g7hv last.ckpt",
    // "random weights (tests)", "trained by temos-viz train ...").
    std::string provenance;
    // Name of the weights file inside the bundle.
    std::string weights_file = "weights.safetensors";
    TextsConfig texts;  // empty when the bundle does not say (converted official checkpoints)
    SamplingConfig sampling;
};

// config.json <-> BundleConfig. parse throws InputError "<origin>: field 'x.y': ..." for missing,
// mistyped or out-of-range fields, unknown kinds and a too-new format version. Unknown fields are
// ignored (forward compatibility within a format version).
BundleConfig parse_bundle_config(const std::string& json_text, const std::string& origin);
std::string bundle_config_to_json(const BundleConfig& config);

// A loaded bundle: its config, its mapped weights, the directory it came from.
struct ModelBundle {
    std::string dir;
    BundleConfig config;
    SafeTensors weights;

    // dir + "/" + name.
    std::string file(const std::string& name) const;
    // Path of a kind-specific file by role ("vocab"); throws InputError when the role is absent.
    std::string file_for_role(const std::string& role) const;
};

// Reads dir/config.json, checks that every listed file exists, maps and validates the weights
// (SafeTensors::load with `options`). Throws InputError naming the file and field.
ModelBundle load_bundle(const std::string& dir, const SafeTensorsLoadOptions& options = {});

// Writes config.json and weights.safetensors into `dir` (created when missing, its parent must
// exist), each through write_file_atomically. Kind-specific files are the caller's to write.
void write_bundle(const std::string& dir, const BundleConfig& config,
                  const SafeTensorsWriter& weights);

// What the architecture expects of one tensor.
struct TensorSpec {
    std::string name;
    std::vector<std::int64_t> shape;
    DType dtype = DType::kF32;
};

struct CheckTensorsOptions {
    // Float tensors may be stored in another float dtype than the spec's (e.g. BF16 weights for a
    // F32 spec): the loader converts. Off by default: dtypes must match exactly.
    bool allow_float_conversion = false;
    // Tensors in the file that no spec names are an error unless listed here by prefix.
    std::vector<std::string> ignored_prefixes;
};

// Checks `weights` against `expected`: every spec present, with its shape and dtype, and no tensor
// left over. Collects every problem and throws one InputError:
//   "<origin>: 3 tensor problems: missing tensor 'a.weight' [256, 64] F32; tensor 'b.bias' has
//    shape [255], expected [256]; unknown tensor 'c' (not part of the architecture)"
// (listing at most 10, then "... and N more").
void check_tensors(const SafeTensors& weights, const std::vector<TensorSpec>& expected,
                   const CheckTensorsOptions& options = {});

}  // namespace tv
