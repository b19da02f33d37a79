// checkpoint.cpp: bundle and checkpoint files, --init, the training history (see train_torch.h).
#include "train/train_torch.h"

#include <filesystem>
#include <sstream>

#include "model/bundle.h"
#include "model/temos_net.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "train/sentences.h"

namespace tv::training {

namespace fs = std::filesystem;

namespace {

// torch::save into path.tmp, then renamed over path: the file is the old one or the new one, whole.
void save_torch_atomically(const std::function<void(const std::string&)>& save, const std::string& path) {
    const std::string tmp = path + ".tmp";
    save(tmp);
    fs::rename(tmp, path);
}

}  // namespace

double init_from_bundle(net::TemosNetImpl& model, const TrainOptions& o) {
    const ModelBundle bundle = load_bundle(o.init_from);
    const auto& a = bundle.config.architecture;
    if (a.num_layers != o.arch.layers || a.latent_dim != o.arch.latent || a.ff_size != o.arch.ff ||
        a.num_heads != o.arch.heads)
        throw InputError("--init: " + o.init_from + " has layers " + std::to_string(a.num_layers) + ", latent " +
                         std::to_string(a.latent_dim) + ", ff " + std::to_string(a.ff_size) + ", heads " +
                         std::to_string(a.num_heads) + ", unlike the options");
    const TemosArch bundle_arch = temos_arch_from_config(bundle.config);
    const bool has_film = bundle_arch.decoder_query_film, has_tempo = bundle_arch.decoder_query_tempo;
    if (!o.arch.query_film && has_film)
        throw InputError("--init: " + o.init_from + " has a latent-modulated decoder: add --decoder-film");
    if (!o.arch.query_tempo && has_tempo)
        throw InputError("--init: " + o.init_from + " has a decoder tempo: add --decoder-tempo");
    if (has_tempo && bundle_arch.decoder_tempo_range != o.arch.tempo_range) {
        // The same weights at another range play another tempo: not the bundle's function.
        const std::string range = nlohmann::json(bundle_arch.decoder_tempo_range).dump();
        throw InputError("--init: " + o.init_from + " has a tempo range of " + range + ": add --tempo-range " + range);
    }
    for (auto& p : model.named_parameters(true)) {
        // Adding --decoder-film or --decoder-tempo to a bundle without it keeps the new module's
        // zero initialisation: training starts from exactly the bundle's function.
        if (!has_film && p.key().rfind("motiondecoder.query_film.", 0) == 0) continue;
        if (!has_tempo && p.key().rfind("motiondecoder.query_tempo.", 0) == 0) continue;
        const TensorInfo* info = bundle.weights.find(p.key());
        if (!info) throw InputError("--init: " + o.init_from + " has no tensor '" + p.key() + "'");
        if (info->numel() != p.value().numel())
            throw InputError("--init: " + o.init_from + ": tensor '" + p.key() + "' has the wrong shape");
        net::copy_bundle_tensor(bundle.weights, p.key(), p.value());
    }
    return bundle.config.sampling.text_sigma_scale;
}

SafeTensorsWriter weights_writer(net::TemosNetImpl& model, bool float16) {
    SafeTensorsWriter w;
    torch::NoGradGuard no_grad;
    for (const auto& p : model.named_parameters(true)) {
        const auto t = p.value().detach().to(torch::kFloat32).contiguous();
        std::vector<int64_t> shape(t.sizes().begin(), t.sizes().end());
        if (float16) {
            const float* src = t.data_ptr<float>();
            std::vector<uint16_t> half(static_cast<size_t>(t.numel()));
            for (size_t i = 0; i < half.size(); ++i) half[i] = f16_from_float(src[i]);
            w.add(p.key(), DType::kF16, shape, half.data(), half.size() * sizeof(uint16_t));
        } else {
            w.add_f32(p.key(), shape, t.data_ptr<float>());
        }
    }
    w.set_metadata("format", "pt");
    return w;
}

namespace {

// The window's latent map and example list (each action's reference sentence) and its marking of
// words training never used (held-out words included: training never sees them).
TextsConfig training_texts() {
    TextsConfig t;
    for (const std::string& content : known_contents()) t.reference_sentences.push_back(reference_sentence(content));
    t.training_words = sentence_vocabulary({PhrasingSet::kTrain});
    return t;
}

}  // namespace

void write_glove_bundle(net::TemosNetImpl& model, const TrainOptions& o, const MotionDataset& ds,
                        const GloveTable& table, const std::string& provenance) {
    fs::create_directories(o.out);
    BundleConfig cfg;
    cfg.architecture.latent_dim = o.arch.latent;
    cfg.architecture.ff_size = o.arch.ff;
    cfg.architecture.num_heads = o.arch.heads;
    cfg.architecture.num_layers = o.arch.layers;
    cfg.architecture.decoder_queries =
        o.arch.query_tempo ? "latent_film_tempo" : o.arch.query_film ? "latent_film" : "positional";
    cfg.architecture.decoder_tempo_range = o.arch.tempo_range;
    cfg.architecture.dropout = o.dropout;
    cfg.text_encoder.kind = TextEncoderKind::kGlove;
    cfg.text_encoder.glove.vocab_size = table.size();
    cfg.text_encoder.glove.dim = kGloveDim;
    cfg.text_encoder.files = {{kGloveVocabRole, kGloveVocabFile}, {kGloveVectorsRole, kGloveVectorsFile}};
    cfg.features.mean.assign(ds.stats.mean.begin(), ds.stats.mean.end());
    cfg.features.std.assign(ds.stats.std.begin(), ds.stats.std.end());
    cfg.provenance = provenance;
    cfg.texts = training_texts();
    table.save(o.out);
    write_bundle(o.out, cfg, weights_writer(model, o.float16_weights));
}

nlohmann::json history_json(const std::vector<EpochRecord>& h) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& r : h)
        a.push_back({{"epoch", r.epoch}, {"train_loss", r.train_loss}, {"train_rec_text", r.train_rec_text},
                     {"train_rec_motion", r.train_rec_motion}, {"train_kl", r.train_kl},
                     {"train_latent", r.train_latent}, {"val_loss", r.val_loss}, {"val_rec_text", r.val_rec_text},
                     {"val_rec_motion", r.val_rec_motion}, {"val_limb_motion", r.val_limb_motion},
                     {"val_limb_text", r.val_limb_text}, {"val_trajectory", r.val_trajectory}, {"lr", r.lr},
                     {"seconds", r.seconds}, {"steps", r.steps}});
    return a;
}

std::vector<EpochRecord> history_from_json(const nlohmann::json& a) {
    std::vector<EpochRecord> h;
    for (const auto& j : a) {
        EpochRecord r;
        r.epoch = j.at("epoch");
        r.train_loss = j.at("train_loss");
        r.train_rec_text = j.at("train_rec_text");
        r.train_rec_motion = j.at("train_rec_motion");
        r.train_kl = j.at("train_kl");
        r.train_latent = j.at("train_latent");
        r.val_loss = j.at("val_loss");
        r.val_rec_text = j.at("val_rec_text");
        r.val_rec_motion = j.at("val_rec_motion");
        r.val_limb_motion = j.value("val_limb_motion", 0.0);
        r.val_limb_text = j.value("val_limb_text", 0.0);
        r.val_trajectory = j.value("val_trajectory", 0.0);
        r.lr = j.value("lr", 0.0);
        r.seconds = j.at("seconds");
        r.steps = j.at("steps");
        h.push_back(r);
    }
    return h;
}

void save_checkpoint(const std::string& dir, net::TemosNet& model, torch::optim::AdamW& optimizer,
                     const CheckpointState& c, const TrainOptions& o) {
    fs::create_directories(dir);
    const std::string suffix = "-" + std::to_string(c.steps) + ".pt";
    const std::string model_file = "model" + suffix, optimizer_file = "optimizer" + suffix;
    save_torch_atomically([&](const std::string& p) { torch::save(model, p); }, (fs::path(dir) / model_file).string());
    save_torch_atomically([&](const std::string& p) { torch::save(optimizer, p); }, (fs::path(dir) / optimizer_file).string());
    nlohmann::json state;
    state["epoch"] = c.epoch;
    state["steps"] = c.steps;
    state["seconds"] = c.seconds;
    state["world_size"] = c.world_size;
    state["global_batch"] = c.global_batch;
    state["model_file"] = model_file;
    state["optimizer_file"] = optimizer_file;
    state["options"] = {{"layers", o.arch.layers}, {"latent", o.arch.latent}, {"ff", o.arch.ff},
                        {"heads", o.arch.heads}, {"decoder_film", o.arch.query_film},
                        {"decoder_tempo", o.arch.query_tempo}, {"tempo_range", o.arch.tempo_range},
                        {"seed", o.seed},
                        {"batch", o.batch},      {"lr", o.lr}};
    state["history"] = history_json(c.history);
    write_file_atomically((fs::path(dir) / "state.json").string(), state.dump(1));
    // The new state names the new files; the previous checkpoint's files can go.
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        const bool ours = (name.rfind("model", 0) == 0 || name.rfind("optimizer", 0) == 0) && e.path().extension() == ".pt";
        if (ours && name != model_file && name != optimizer_file) fs::remove(e.path());
    }
}

CheckpointState load_checkpoint(const std::string& dir, net::TemosNet& model, torch::optim::AdamW& optimizer,
                                const TrainOptions& o) {
    const fs::path state_path = fs::path(dir) / "state.json";
    if (!fs::is_regular_file(state_path)) throw InputError("--resume: no checkpoint at " + state_path.string());
    nlohmann::json state;
    try {
        state = nlohmann::json::parse(read_file(state_path.string()));
    } catch (const nlohmann::json::exception& e) {
        throw InputError(state_path.string() + ": not a training state (" + e.what() + ")");
    }
    const auto& a = state.at("options");
    const double tempo_range = a.value("tempo_range", ArchitectureConfig::kDecoderTempoRangeDefault);
    if (a.at("layers") != o.arch.layers || a.at("latent") != o.arch.latent || a.at("ff") != o.arch.ff ||
        a.at("heads") != o.arch.heads || a.value("decoder_film", false) != o.arch.query_film ||
        a.value("decoder_tempo", false) != o.arch.query_tempo || tempo_range != o.arch.tempo_range)
        throw InputError("--resume: the checkpoint's architecture (layers " + a.at("layers").dump() + ", latent " +
                         a.at("latent").dump() + ", ff " + a.at("ff").dump() + ", heads " + a.at("heads").dump() +
                         ", decoder film " + a.value("decoder_film", nlohmann::json(false)).dump() +
                         ", decoder tempo " + a.value("decoder_tempo", nlohmann::json(false)).dump() +
                         ", tempo range " + nlohmann::json(tempo_range).dump() +
                         ") differs from the options");
    torch::load(model, (fs::path(dir) / state.value("model_file", std::string("model.pt"))).string());
    torch::load(optimizer, (fs::path(dir) / state.value("optimizer_file", std::string("optimizer.pt"))).string());
    CheckpointState c;
    c.epoch = state.at("epoch").get<int>();
    c.steps = state.at("steps").get<long long>();
    c.seconds = state.at("seconds").get<double>();
    c.world_size = state.value("world_size", 1);
    c.global_batch = state.value("global_batch", a.at("batch").get<int>());
    c.history = history_from_json(state.at("history"));
    return c;
}

std::string optimizer_bytes(torch::optim::AdamW& optimizer) {
    std::ostringstream out;
    torch::save(optimizer, out);
    return out.str();
}

void load_optimizer_bytes(torch::optim::AdamW& optimizer, const std::string& bytes) {
    std::istringstream in(bytes);
    torch::load(optimizer, in);
}

}  // namespace tv::training
