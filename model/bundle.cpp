// bundle.cpp: config.json schema, bundle loading and the tensor-list check (see bundle.h).
#include "model/bundle.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>

#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "motion/error.h"
#include "motion/file_io.h"

namespace tv {
namespace {

using json = nlohmann::json;

const char* const kFormatName = "temos-viz-bundle";

bool is_regular_file(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}
bool is_directory(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// Reads typed fields of one JSON object and names "section.field" in every error.
class Fields {
public:
    Fields(const json& object, std::string prefix, const std::string& origin)
        : object_(object), prefix_(std::move(prefix)), origin_(origin) {}

    [[noreturn]] void fail(const std::string& field, const std::string& message) const {
        throw InputError(origin_ + ": field '" + prefix_ + field + "': " + message);
    }
    bool has(const std::string& field) const { return object_.contains(field); }
    const json& get(const std::string& field) const {
        auto it = object_.find(field);
        if (it == object_.end()) fail(field, "missing");
        return *it;
    }
    Fields sub(const std::string& field) const {
        const json& v = get(field);
        if (!v.is_object()) fail(field, "must be an object");
        return Fields(v, prefix_ + field + ".", origin_);
    }
    int integer(const std::string& field, int lo, int hi) const {
        const json& v = get(field);
        if (!v.is_number_integer()) fail(field, "must be an integer");
        const std::int64_t x = v.get<std::int64_t>();
        if (x < lo || x > hi)
            fail(field, std::to_string(x) + " is outside [" + std::to_string(lo) + ", " +
                            std::to_string(hi) + "]");
        return static_cast<int>(x);
    }
    double number(const std::string& field, double lo, double hi) const {
        const json& v = get(field);
        if (!v.is_number()) fail(field, "must be a number");
        const double x = v.get<double>();
        if (!std::isfinite(x) || x < lo || x > hi)
            fail(field, std::to_string(x) + " is outside [" + std::to_string(lo) + ", " +
                            std::to_string(hi) + "]");
        return x;
    }
    std::string string(const std::string& field) const {
        const json& v = get(field);
        if (!v.is_string()) fail(field, "must be a string");
        return v.get<std::string>();
    }
    std::string choice(const std::string& field, const std::vector<std::string>& allowed) const {
        const std::string s = string(field);
        for (const std::string& a : allowed)
            if (s == a) return s;
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
        fail(field, "\"" + s + "\" is not one of " + list);
    }
    std::vector<std::string> strings(const std::string& field) const {
        const json& v = get(field);
        if (!v.is_array()) fail(field, "must be an array of strings");
        std::vector<std::string> out;
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (!v[i].is_string() || v[i].get<std::string>().empty())
                fail(field + "[" + std::to_string(i) + "]", "must be a non-empty string");
            out.push_back(v[i].get<std::string>());
        }
        return out;
    }
    std::vector<float> floats(const std::string& field, std::size_t count) const {
        const json& v = get(field);
        if (!v.is_array()) fail(field, "must be an array of numbers");
        if (v.size() != count)
            fail(field, "has " + std::to_string(v.size()) + " values, expected " +
                            std::to_string(count) + " (architecture.nfeats)");
        std::vector<float> out;
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (!v[i].is_number()) fail(field + "[" + std::to_string(i) + "]", "must be a number");
            const float x = static_cast<float>(v[i].get<double>());
            if (!std::isfinite(x)) fail(field + "[" + std::to_string(i) + "]", "not finite");
            out.push_back(x);
        }
        return out;
    }

private:
    const json& object_;
    std::string prefix_;
    const std::string& origin_;
};

// A file name inside the bundle directory: no directories, no way out of it.
void check_plain_file_name(const Fields& f, const std::string& field, const std::string& name) {
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos)
        f.fail(field, "\"" + name + "\" must be a plain file name inside the bundle directory");
}

// float -> the shortest decimal that reads back as the same float (via "%.9g").
json float_json(float x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(x));
    return json(std::strtod(buf, nullptr));
}

}  // namespace

const char* text_encoder_kind_name(TextEncoderKind kind) {
    switch (kind) {
    case TextEncoderKind::kDistilBert: return "distilbert";
    case TextEncoderKind::kGlove: return "glove";
    }
    return "?";
}

BundleConfig parse_bundle_config(const std::string& json_text, const std::string& origin) {
    json root;
    try {
        root = json::parse(json_text);
    } catch (const json::parse_error& e) {
        throw InputError(origin + ": not valid JSON: " + e.what());
    }
    if (!root.is_object()) throw InputError(origin + ": must be a JSON object");
    const Fields top(root, "", origin);
    BundleConfig c;
    if (top.string("format") != kFormatName)
        top.fail("format", "must be \"" + std::string(kFormatName) + "\"");
    c.format_version = top.integer("format_version", 1, 1 << 30);
    if (c.format_version > kBundleFormatVersion)
        top.fail("format_version", std::to_string(c.format_version) +
                                       " is newer than this program reads (" +
                                       std::to_string(kBundleFormatVersion) + "): update temos-viz");
    if (top.has("provenance")) c.provenance = top.string("provenance");
    c.weights_file = top.string("weights");
    check_plain_file_name(top, "weights", c.weights_file);

    const Fields a = top.sub("architecture");
    ArchitectureConfig& arch = c.architecture;
    arch.latent_dim = a.integer("latent_dim", 1, 1 << 16);
    arch.ff_size = a.integer("ff_size", 1, 1 << 20);
    arch.num_heads = a.integer("num_heads", 1, 1024);
    arch.num_layers = a.integer("num_layers", 1, 1024);
    arch.dropout = a.number("dropout", 0.0, 0.999);
    arch.activation = a.choice("activation", {"gelu", "relu"});
    arch.nfeats = a.integer("nfeats", 1, 1 << 16);
    arch.max_frames = a.integer("max_frames", 1, 1 << 20);
    if (a.has("decoder_queries"))
        arch.decoder_queries = a.choice("decoder_queries", {"positional", "latent_film", "latent_film_tempo"});
    if (a.has("decoder_tempo_range"))
        arch.decoder_tempo_range = a.number("decoder_tempo_range", ArchitectureConfig::kDecoderTempoRangeMin,
                                            ArchitectureConfig::kDecoderTempoRangeMax);
    if (arch.latent_dim % arch.num_heads != 0)
        a.fail("num_heads", std::to_string(arch.num_heads) + " does not divide latent_dim " +
                                std::to_string(arch.latent_dim));

    const Fields t = top.sub("text_encoder");
    TextEncoderConfig& te = c.text_encoder;
    const std::string kind = t.choice("kind", {"distilbert", "glove"});
    te.kind = kind == "distilbert" ? TextEncoderKind::kDistilBert : TextEncoderKind::kGlove;
    if (te.kind == TextEncoderKind::kDistilBert) {
        const Fields d = t.sub("distilbert");
        DistilBertConfig& b = te.distilbert;
        b.vocab_size = d.integer("vocab_size", 1, 1 << 24);
        b.dim = d.integer("dim", 1, 1 << 16);
        b.num_layers = d.integer("num_layers", 1, 1024);
        b.num_heads = d.integer("num_heads", 1, 1024);
        b.hidden_dim = d.integer("hidden_dim", 1, 1 << 20);
        b.max_positions = d.integer("max_positions", 3, 1 << 20);
        b.layer_norm_eps = d.number("layer_norm_eps", 1e-30, 1.0);
        if (b.dim % b.num_heads != 0)
            d.fail("num_heads", std::to_string(b.num_heads) + " does not divide dim " +
                                    std::to_string(b.dim));
    } else {
        const Fields g = t.sub("glove");
        te.glove.vocab_size = g.integer("vocab_size", 1, 1 << 24);
        te.glove.dim = g.integer("dim", 1, 1 << 16);
    }
    const Fields files = t.sub("files");
    const json& files_json = t.get("files");
    for (auto it = files_json.begin(); it != files_json.end(); ++it) {
        const std::string name = files.string(it.key());
        check_plain_file_name(files, it.key(), name);
        te.files.emplace_back(it.key(), name);
    }
    if (te.kind == TextEncoderKind::kDistilBert && !files.has("vocab"))
        files.fail("vocab", "missing (the distilbert kind needs its vocab.txt)");

    const Fields f = top.sub("features");
    FeatureConfig& feat = c.features;
    feat.kind = f.choice("kind", {"rifke"});
    feat.heading_mode = f.choice("heading_mode", {"official_knees_elbows", "hips_shoulders"});
    feat.fps = f.number("fps", 1e-3, 1e6);
    feat.mean = f.floats("mean", static_cast<std::size_t>(arch.nfeats));
    feat.std = f.floats("std", static_cast<std::size_t>(arch.nfeats));
    for (std::size_t i = 0; i < feat.std.size(); ++i)
        if (!(feat.std[i] > 0.0f))
            f.fail("std[" + std::to_string(i) + "]",
                   std::to_string(feat.std[i]) + " must be > 0 (features are divided by it)");

    if (top.has("texts")) {
        const Fields texts = top.sub("texts");
        c.texts.reference_sentences = texts.strings("reference_sentences");
        c.texts.training_words = texts.strings("training_words");
    }
    if (top.has("sampling"))
        c.sampling.text_sigma_scale = top.sub("sampling").number("text_sigma_scale", 1e-3, 100.0);
    return c;
}

std::string bundle_config_to_json(const BundleConfig& c) {
    json root = json::object();
    root["format"] = kFormatName;
    root["format_version"] = c.format_version;
    root["provenance"] = c.provenance;
    root["weights"] = c.weights_file;
    const ArchitectureConfig& a = c.architecture;
    root["architecture"] = {{"latent_dim", a.latent_dim}, {"ff_size", a.ff_size},
                            {"num_heads", a.num_heads},   {"num_layers", a.num_layers},
                            {"dropout", a.dropout},       {"activation", a.activation},
                            {"nfeats", a.nfeats},         {"max_frames", a.max_frames},
                            {"decoder_queries", a.decoder_queries}};
    if (a.decoder_queries == "latent_film_tempo") root["architecture"]["decoder_tempo_range"] = a.decoder_tempo_range;
    const TextEncoderConfig& t = c.text_encoder;
    json te = {{"kind", text_encoder_kind_name(t.kind)}};
    if (t.kind == TextEncoderKind::kDistilBert) {
        const DistilBertConfig& b = t.distilbert;
        te["distilbert"] = {{"vocab_size", b.vocab_size}, {"dim", b.dim},
                            {"num_layers", b.num_layers}, {"num_heads", b.num_heads},
                            {"hidden_dim", b.hidden_dim}, {"max_positions", b.max_positions},
                            {"layer_norm_eps", b.layer_norm_eps}};
    } else {
        te["glove"] = {{"vocab_size", t.glove.vocab_size}, {"dim", t.glove.dim}};
    }
    json files = json::object();
    for (const auto& [role, name] : t.files) files[role] = name;
    te["files"] = files;
    root["text_encoder"] = te;
    json mean = json::array(), std = json::array();
    for (float x : c.features.mean) mean.push_back(float_json(x));
    for (float x : c.features.std) std.push_back(float_json(x));
    root["features"] = {{"kind", c.features.kind}, {"heading_mode", c.features.heading_mode},
                        {"fps", c.features.fps},   {"mean", mean},
                        {"std", std}};
    if (!c.texts.reference_sentences.empty() || !c.texts.training_words.empty())
        root["texts"] = {{"reference_sentences", c.texts.reference_sentences},
                         {"training_words", c.texts.training_words}};
    if (c.sampling.text_sigma_scale != 1.0) root["sampling"] = {{"text_sigma_scale", c.sampling.text_sigma_scale}};
    return root.dump(2) + "\n";
}

std::string ModelBundle::file(const std::string& name) const { return dir + "/" + name; }

std::string ModelBundle::file_for_role(const std::string& role) const {
    for (const auto& [r, name] : config.text_encoder.files)
        if (r == role) return file(name);
    throw InputError(file("config.json") + ": field 'text_encoder.files." + role + "': missing");
}

ModelBundle load_bundle(const std::string& dir, const SafeTensorsLoadOptions& options) {
    if (!is_directory(dir))
        throw InputError(dir + ": not a model bundle directory (it does not exist or is a file)");
    ModelBundle b;
    b.dir = dir;
    const std::string config_path = b.file("config.json");
    if (!is_regular_file(config_path))
        throw InputError(config_path + ": missing (every model bundle has a config.json)");
    b.config = parse_bundle_config(read_file(config_path), config_path);
    for (const auto& [role, name] : b.config.text_encoder.files)
        if (!is_regular_file(b.file(name)))
            throw InputError(b.file(name) + ": missing (config.json lists it as text_encoder.files." +
                             role + ")");
    const std::string weights_path = b.file(b.config.weights_file);
    if (!is_regular_file(weights_path))
        throw InputError(weights_path + ": missing (config.json field 'weights')");
    b.weights = SafeTensors::load(weights_path, options);
    return b;
}

void write_bundle(const std::string& dir, const BundleConfig& config,
                  const SafeTensorsWriter& weights) {
    if (!is_directory(dir) && ::mkdir(dir.c_str(), 0777) != 0)
        throw InputError(dir + ": cannot create the bundle directory: " + std::strerror(errno));
    // Validate what we write with the same rules the reader applies.
    const std::string text = bundle_config_to_json(config);
    parse_bundle_config(text, dir + "/config.json");
    weights.write(dir + "/" + config.weights_file);
    write_file_atomically(dir + "/config.json", text);
}

void check_tensors(const SafeTensors& weights, const std::vector<TensorSpec>& expected,
                   const CheckTensorsOptions& options) {
    std::vector<std::string> problems;
    std::set<std::string> known;
    for (const TensorSpec& spec : expected) {
        known.insert(spec.name);
        const TensorInfo* t = weights.find(spec.name);
        if (!t) {
            problems.push_back("missing tensor '" + spec.name + "' " + shape_to_string(spec.shape) +
                               " " + dtype_name(spec.dtype));
            continue;
        }
        if (t->shape != spec.shape)
            problems.push_back("tensor '" + spec.name + "' has shape " + shape_to_string(t->shape) +
                               ", expected " + shape_to_string(spec.shape));
        const bool convertible = options.allow_float_conversion && dtype_is_float(t->dtype) &&
                                 dtype_is_float(spec.dtype);
        if (t->dtype != spec.dtype && !convertible)
            problems.push_back("tensor '" + spec.name + "' has dtype " + dtype_name(t->dtype) + ", expected " +
                               (options.allow_float_conversion ? std::string("a float type (F16, BF16, F32 or F64)")
                                                               : dtype_name(spec.dtype)));
    }
    for (const TensorInfo& t : weights.tensors()) {
        if (known.count(t.name)) continue;
        bool ignored = false;
        for (const std::string& prefix : options.ignored_prefixes)
            ignored = ignored || t.name.compare(0, prefix.size(), prefix) == 0;
        if (!ignored)
            problems.push_back("unknown tensor '" + t.name + "' " + shape_to_string(t.shape) +
                               " (not part of the architecture)");
    }
    if (problems.empty()) return;
    std::string msg = weights.origin() + ": " +
                      (problems.size() == 1 ? std::string("1 tensor problem")
                                            : std::to_string(problems.size()) + " tensor problems") +
                      ": ";
    const std::size_t shown = std::min<std::size_t>(problems.size(), 10);
    for (std::size_t i = 0; i < shown; ++i) msg += (i ? "; " : "") + problems[i];
    if (problems.size() > shown) msg += "; ... and " + std::to_string(problems.size() - shown) + " more";
    throw InputError(msg);
}

}  // namespace tv
