// train_torch.h: the trainer's pieces that work on tensors (internal to train/; includes torch).
//
// train/batches.cpp   samples and padded batches of clips, the epoch's batch order
// train/losses.cpp    the TEMOS losses of a batch and the validation limb-speed measure
// train/checkpoint.cpp  bundle and checkpoint files, --init, the training history
// train/train.cpp     the loop that uses them (train_temos) and the step benchmark
#pragma once

#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "model/glove.h"
#include "model/safetensors.h"
#include "model/temos_net_torch.h"
#include "train/dataset.h"
#include "train/train.h"

namespace tv::training {

// [SECTION] Batches (train/batches.cpp)

// One clip of a batch, as the loop sees it: frames [start, start + frames) of `features`.
struct Sample {
    const Features* features = nullptr;
    std::vector<int> word_ids;
    int start = 0;
    int frames = 0;
};

// A whole clip, or (crop_frames > 0) a random window of at most crop_frames frames of it. With
// `starts` (phase-aligned training), the clip or window begins at one of those frames, drawn at
// random among those that leave at least 10 frames.
Sample make_sample(const Features* f, std::vector<int> word_ids, int crop_frames, std::mt19937_64& rng,
                   const std::vector<int>& starts = {});

struct Batch {
    torch::Tensor features;   // [B, T, 64] normalised, padded with 0
    torch::Tensor valid;      // [B, T] bool
    torch::Tensor words;      // [B, L, 100]
    torch::Tensor words_valid;  // [B, L] bool
};

Batch make_batch(const std::vector<Sample>& samples, const FeatureStats& stats, const torch::Tensor& table);

// The epoch's batches: shuffled clips, pools of 8 batches sorted by length, batch order shuffled.
std::vector<std::vector<int>> epoch_batches(const std::vector<int>& clips, const MotionDataset& ds, int batch,
                                            std::mt19937_64& rng);

std::vector<int> encode_ids(const GloveTable& table, const std::string& sentence);

// The clips named by --only-clips (any split); InputError naming the first one that is missing.
std::vector<int> named_clips(const MotionDataset& ds, const std::vector<std::string>& names);

// [SECTION] Losses (train/losses.cpp)

// Per dimension, std of the normalised features' frame-to-frame differences over `clips` (originals
// and mirrors), as the reciprocal that velocity_loss multiplies by.
torch::Tensor velocity_inverse_std(const MotionDataset& ds, const std::vector<int>& clips);

struct Losses {
    torch::Tensor total, rec_text, rec_motion, kl, latent, velocity;
};

Losses compute_losses(net::TemosNetImpl& model, const Batch& batch, const TrainOptions& o,
                      const torch::Tensor& velocity_inv_std);

// Validation limb speed of both paths over that of the real clips (EpochRecord::val_limb_*): the
// motion path decodes the encoder's mean, the text path one sample of each sentence (fixed seed).
std::pair<double, double> validation_limb_ratios(net::TemosNetImpl& model, const std::vector<Sample>& samples,
                                                 const FeatureStats& stats, const torch::Tensor& table, int batch,
                                                 uint64_t seed);

// [SECTION] Files (train/checkpoint.cpp)

void save_torch_atomically(const std::function<void(const std::string&)>& save, const std::string& path);

// --init: copies every parameter of a bundle of the same architecture into the model.
void init_from_bundle(net::TemosNetImpl& model, const TrainOptions& o);

// The model's parameters as safetensors (float16 or float32, official names).
SafeTensorsWriter weights_writer(net::TemosNetImpl& model, bool float16);

// The bundle: config.json + weights.safetensors + the GloVe files.
void write_glove_bundle(net::TemosNetImpl& model, const TrainOptions& o, const MotionDataset& ds,
                        const GloveTable& table, const std::string& provenance);

nlohmann::json history_json(const std::vector<EpochRecord>& h);

std::vector<EpochRecord> history_from_json(const nlohmann::json& a);

}  // namespace tv::training
