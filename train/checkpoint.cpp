// checkpoint.cpp: bundle and checkpoint files, --init, the training history (see train_torch.h).
#include "train/train_torch.h"

#include <filesystem>

#include "model/bundle.h"
#include "motion/error.h"

namespace tv::training {

namespace fs = std::filesystem;

void save_torch_atomically(const std::function<void(const std::string&)>& save, const std::string& path) {
    const std::string tmp = path + ".tmp";
    save(tmp);
    fs::rename(tmp, path);
}

void init_from_bundle(net::TemosNetImpl& model, const TrainOptions& o) {
    const ModelBundle bundle = load_bundle(o.init_from);
    const auto& a = bundle.config.architecture;
    if (a.num_layers != o.arch.layers || a.latent_dim != o.arch.latent || a.ff_size != o.arch.ff ||
        a.num_heads != o.arch.heads)
        throw InputError("--init: " + o.init_from + " has layers " + std::to_string(a.num_layers) + ", latent " +
                         std::to_string(a.latent_dim) + ", ff " + std::to_string(a.ff_size) + ", heads " +
                         std::to_string(a.num_heads) + ", unlike the options");
    for (auto& p : model.named_parameters(true)) {
        const TensorInfo* info = bundle.weights.find(p.key());
        if (!info) throw InputError("--init: " + o.init_from + " has no tensor '" + p.key() + "'");
        if (info->numel() != p.value().numel())
            throw InputError("--init: " + o.init_from + ": tensor '" + p.key() + "' has the wrong shape");
        net::copy_bundle_tensor(bundle.weights, p.key(), p.value());
    }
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

void write_glove_bundle(net::TemosNetImpl& model, const TrainOptions& o, const MotionDataset& ds,
                        const GloveTable& table, const std::string& provenance) {
    fs::create_directories(o.out);
    BundleConfig cfg;
    cfg.architecture.latent_dim = o.arch.latent;
    cfg.architecture.ff_size = o.arch.ff;
    cfg.architecture.num_heads = o.arch.heads;
    cfg.architecture.num_layers = o.arch.layers;
    cfg.architecture.dropout = o.dropout;
    cfg.text_encoder.kind = TextEncoderKind::kGlove;
    cfg.text_encoder.glove.vocab_size = table.size();
    cfg.text_encoder.glove.dim = kGloveDim;
    cfg.text_encoder.files = {{kGloveVocabRole, kGloveVocabFile}, {kGloveVectorsRole, kGloveVectorsFile}};
    cfg.features.mean.assign(ds.stats.mean.begin(), ds.stats.mean.end());
    cfg.features.std.assign(ds.stats.std.begin(), ds.stats.std.end());
    cfg.provenance = provenance;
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
                     {"val_limb_text", r.val_limb_text}, {"lr", r.lr}, {"seconds", r.seconds}, {"steps", r.steps}});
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
        r.lr = j.value("lr", 0.0);
        r.seconds = j.at("seconds");
        r.steps = j.at("steps");
        h.push_back(r);
    }
    return h;
}

}  // namespace tv::training
