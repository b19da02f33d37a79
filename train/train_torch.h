// train_torch.h: the trainer's pieces that work on tensors (internal to train/; includes torch).
//
// train/training_data.cpp  options checking, the data set and GloVe table, the rank agreement
// train/batches.cpp   samples and padded batches of clips, the epoch's batch order
// train/losses.cpp    the TEMOS losses of a batch and the validation limb-speed measure
// train/checkpoint.cpp  bundle and checkpoint files, --init, the training history
// train/train.cpp     the loop that uses them (train_temos)
// train/step_benchmark.cpp  the step benchmark (benchmark_train_step)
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

// [SECTION] Set-up shared by training and the step benchmark (train/train.cpp)

// The network's sizes for the options (GloVe text encoder).
TemosArch make_arch(const TrainOptions& o);
// malloc settings that keep a step's freed blocks for the next step (see train.cpp).
void keep_freed_blocks_for_reuse();
// Seconds as "mm:ss" or "h:mm:ss" ("--:--" when unknown), for the training log.
std::string format_duration(double seconds);

// [SECTION] Options and data (train/training_data.cpp)

// InputError naming the flag of the first option out of range or in conflict with another.
void check_options(const TrainOptions& o);

// Constants of the data that some losses need, computed once per run (load_training_data).
struct LossConstants {
    torch::Tensor velocity_inv_std;  // [64] for velocity_loss_sum; needed by --velocity-weight
    // [64] the statistics batches are normalised with; undefined: no root path loss (0).
    torch::Tensor feature_mean, feature_std;
};

// Everything train_temos reads from the data folder and the GloVe package.
struct TrainingData {
    MotionDataset ds;
    std::vector<int> train_clips, val_clips;
    LossConstants loss_constants;
    // Phase-aligned starts per clip and per mirrored clip (--phase-align; empty otherwise).
    std::vector<std::vector<int>> cycle_starts, cycle_starts_mirrored;
    GloveTable table;
    torch::Tensor table_tensor;
};

// Reads the data set (the dataset cache, built when missing), its splits or --only-clips, the
// phase-aligned cycles and the GloVe table (the bundle's own on --resume), logging each.
TrainingData load_training_data(const TrainOptions& o, const std::function<void(const std::string&)>& log);

// The clips one epoch visits: --repeat-contents, then the rare contents' repeats.
std::vector<int> epoch_clip_list(const TrainingData& d, const TrainOptions& o, std::mt19937_64& rng);

// What every rank of a run must agree on, keyed by the flag a user would fix.
nlohmann::json agreement_fields(const TrainOptions& o, const TrainingData& d);

// [SECTION] Batches (train/batches.cpp)

// One clip of a batch, as the loop sees it: frames [start, start + frames) of `features`.
struct Sample {
    const Features* features = nullptr;
    std::vector<int> word_ids;
    int start = 0;
    int frames = 0;
    double cycle_frames = 0;  // cycle_length_frames of the clip's cycle starts; 0 = not periodic
    // The decoder's query positions for the window's frames, on the clip's cycle-warped time
    // (--phase-warp, tv::cycle_warped_positions); empty: the tempo's t * r(z).
    std::vector<float> warped_positions;
};

// The time --phase-warp decodes a periodic clip on: each cycle lasts `reference` units, and each
// cycle's rate stays within exp(+-reach), what the decoder's tempo can take. reference 0: no warp.
struct WarpTime {
    double reference = 0;
    double reach = 0;
};
// The warp of the model `a` describes (tempo_reference_frames, tempo_reach).
WarpTime warp_time(const ArchSizes& a);

// A whole clip, or (crop_frames > 0) a random window of at most crop_frames frames of it. With
// `starts` (phase-aligned training), the clip or window begins at one of those frames, drawn at
// random among those that leave at least 10 frames, and the sample's cycle length is theirs; with
// a `warp` too, its frames get tempo_warped_positions (none when out of reach).
Sample make_sample(const Features* f, std::vector<int> word_ids, int crop_frames, std::mt19937_64& rng,
                   const std::vector<int>& starts = {}, const WarpTime& warp = {});

// tv::cycle_warped_positions with the warp's cycle and rates; empty for fewer than two starts or a
// median cycle the tempo cannot reach.
std::vector<float> tempo_warped_positions(const std::vector<int>& starts, int start, int frames, const WarpTime& warp);

struct Batch {
    torch::Tensor features;   // [B, T, 64] normalised, padded with 0
    torch::Tensor valid;      // [B, T] bool
    torch::Tensor words;      // [B, L, 100]
    torch::Tensor words_valid;  // [B, L] bool
    // [B]: log of each clip's Sample::cycle_frames, and 1 where it has a cycle (else 0), for the
    // decoder tempo's loss (--decoder-tempo).
    torch::Tensor log_cycle_frames, has_cycle;
    // [B, T] the samples' Sample::warped_positions (0 elsewhere) and [B] bool, true where a sample
    // has them; both undefined when none has.
    torch::Tensor warped_positions, has_warp;
};

Batch make_batch(const std::vector<Sample>& samples, const FeatureStats& stats, const torch::Tensor& table);

// What the losses of a global batch are normalised by (all ranks' shards together).
struct BatchNorms {
    double clips = 0;           // N
    double padded_frames = 0;   // N x the longest clip's frames
    double velocity_pairs = 0;  // frame pairs within clips, summed
};

// One rank's part of a global batch: the clips at rows rank, rank + world, ... (interleaved, so
// that the length-sorted batch splits into shards of similar lengths), padded to its own longest
// clip; with the global batch's normalisers and this shard's rows of the global batch's latent
// noise (drawn from `noise_seed` for all N rows, so a clip gets the same noise at any world size).
// With text_samples K > 1 (--text-samples), K - 1 more text noises per clip are drawn after those,
// so that K = 1 keeps the same stream.
struct Shard {
    std::vector<int> rows;  // indices into the global batch
    Batch batch;            // undefined tensors when `rows` is empty
    BatchNorms norms;
    torch::Tensor noise_text, noise_motion;  // [rows, latent]
    torch::Tensor more_noise_text;           // [rows, K - 1, latent]; undefined for K = 1
};
Shard make_shard(const std::vector<Sample>& global, int rank, int world, const FeatureStats& stats,
                 const torch::Tensor& table, int latent, uint64_t noise_seed, int text_samples = 1);

// The epoch's batches: shuffled clips, pools of 8 batches sorted by length, batch order shuffled.
std::vector<std::vector<int>> epoch_batches(const std::vector<int>& clips, const MotionDataset& ds, int batch,
                                            std::mt19937_64& rng);

std::vector<int> encode_ids(const GloveTable& table, const std::string& sentence);

// The clips named by --only-clips (any split); InputError naming the first one that is missing.
std::vector<int> named_clips(const MotionDataset& ds, const std::vector<std::string>& names);

// [SECTION] Losses (train/losses.cpp)

// The cycle length (frames) that decoder tempo 1 stands for: the period of the time encoding's
// channel nearest a walking stride (14 frames, 0.9 Hz at 12.5 fps), 14.9 frames at latent 128.
// A cycle decoded at tempo reference / cycle then runs exactly at that channel's frequency.
double tempo_reference_frames(int64_t latent_dim);
// How far the tempo's targets, and the rates of --phase-warp's time, may go for a tempo of range
// 1/R..R (--tempo-range): |log r| <= 0.95 ln R, short of where the tanh saturates.
double tempo_reach(double tempo_range);

// Per dimension, std of the normalised features' frame-to-frame differences over `clips` (originals
// and mirrors), as the reciprocal that velocity_loss multiplies by.
torch::Tensor velocity_inverse_std(const MotionDataset& ds, const std::vector<int>& clips);

// The weight [64] of each feature dim in the reconstruction loss under --limb-weight (the wrists'
// and ankles' local coordinates count `limb_weight` times); undefined for 1, the paper's plain sum.
torch::Tensor reconstruction_dim_weights(double limb_weight);

// SmoothL1 between decoded and real features [N, T, 64], summed, each dim's terms times its
// weight (`dim_weights` undefined: all 1, the same arithmetic as the unweighted sum).
torch::Tensor reconstruction_sum(const torch::Tensor& out, const torch::Tensor& target,
                                 const torch::Tensor& dim_weights);
// The same per sequence, [N] (summed over frames and dims).
torch::Tensor reconstruction_errors(const torch::Tensor& out, const torch::Tensor& target,
                                    const torch::Tensor& dim_weights);

// The decoder's query positions for latents z [B, latent] of a batch: the warped positions of the
// clips that have them (--phase-warp), t * r(z) for the others; undefined without warped clips
// (the decoder then takes t * r(z) itself).
torch::Tensor query_positions(net::TemosNetImpl& model, const Batch& b, const torch::Tensor& z);

// Sum over a batch's frames after the first (the frames of valid [N, T]) of the distance, metres,
// between the root trajectories on the floor that decoded and real features [N, T, 64]
// (normalised with `mean`, `std`) integrate to: heading = the cumulated heading changes, position
// = the cumulated root velocities turned by the heading, both from 0 at frame 0 (the inverse of
// motion/features.h). The reconstruction loss sees each frame's velocity and heading change on
// its own; a small bias in them costs little there but turns the path, and the error of every
// later frame grows with it (the root APE).
torch::Tensor trajectory_loss_sum(const torch::Tensor& out, const torch::Tensor& target, const torch::Tensor& valid,
                                  const torch::Tensor& mean, const torch::Tensor& std);

// The energy score of two independent samples' root paths against the real one, summed over the
// same frames: (|a - real| + |b - real|) / 2 - |a - b| / 2 per frame, each distance as in
// trajectory_loss_sum, never negative for repulsion <= 1 (triangle inequality). At repulsion 1
// its expectation is, frame by frame, lowest when the samples' positions are drawn as the real
// ones are (a proper scoring rule; for each frame's position, not for whole paths), so, unlike
// trajectory_loss_sum of a sample, it does not reward samples that all take one path: it pulls a
// sample that strays back and pushes two samples on one path apart. `repulsion` < 1 weakens the
// push (0: the two samples' distances alone); the score is then no longer proper and rewards
// narrower samples, which a text path trained on the best of K samples, whose other samples are
// left free, may need.
torch::Tensor trajectory_energy_sum(const torch::Tensor& sample_a, const torch::Tensor& sample_b,
                                    const torch::Tensor& target, const torch::Tensor& valid, const torch::Tensor& mean,
                                    const torch::Tensor& std, double repulsion = 1.0);

struct Losses {
    torch::Tensor total, rec_text, rec_motion, kl, latent, velocity, tempo, trajectory;
    // What validation_limb_speeds reuses: the text path's decoded features and the motion
    // encoder's mean.
    torch::Tensor decoded_text, motion_mu;
};

// The losses of a shard of a global batch, each its share of the global batch's mean (the ranks'
// shares add up to it; with one rank, the mean itself). Latent samples use the shard's noise; when
// the shard has more text noises, the text path uses, per clip, the one whose decoding (without
// dropout or gradient) reconstructs the clip best.
Losses compute_losses(net::TemosNetImpl& model, const Shard& shard, const TrainOptions& o,
                      const LossConstants& constants);

// Limb speed (motion/body_stats.h) summed over a shard's clips: real, decoded through the motion
// path (the encoder's mean) and through the text path (one sample of the sentence). Summed over
// ranks and divided, they give EpochRecord::val_limb_*.
struct LimbSpeedSums {
    double real = 0, motion_path = 0, text_path = 0;
};
// `losses` are compute_losses' of the same shard (its text path is the one measured).
LimbSpeedSums validation_limb_speeds(net::TemosNetImpl& model, const Shard& shard, const Losses& losses,
                                     const std::vector<Sample>& samples, const FeatureStats& stats);

// [SECTION] Files (train/checkpoint.cpp)

// --init: copies every parameter of a bundle of the same architecture into the model. Returns the
// bundle's text sigma scale, which the new bundle does not carry over (it samples as trained).
double init_from_bundle(net::TemosNetImpl& model, const TrainOptions& o);

// The model's parameters as safetensors (float16 or float32, official names).
SafeTensorsWriter weights_writer(net::TemosNetImpl& model, bool float16);

// The bundle: config.json + weights.safetensors + the GloVe files.
void write_glove_bundle(net::TemosNetImpl& model, const TrainOptions& o, const MotionDataset& ds,
                        const GloveTable& table, const std::string& provenance);

nlohmann::json history_json(const std::vector<EpochRecord>& h);

std::vector<EpochRecord> history_from_json(const nlohmann::json& a);

// Where a run stands, as OUT/checkpoint/state.json keeps it.
struct CheckpointState {
    int epoch = 0;           // last finished epoch
    long long steps = 0;
    double seconds = 0;      // of training, all sessions
    int world_size = 1;      // of the run that wrote it (a resume may use another)
    int global_batch = 32;
    std::vector<EpochRecord> history;
};

// Writes the model, the optimiser and then state.json (atomically) into `dir`; the state names the
// model and optimiser files it goes with, so a run killed at any moment leaves the previous
// checkpoint or the new one, whole.
void save_checkpoint(const std::string& dir, net::TemosNet& model, torch::optim::AdamW& optimizer,
                     const CheckpointState& state, const TrainOptions& o);
// Loads the checkpoint in `dir` into model and optimiser; InputError naming the file when there is
// none or its architecture differs from the options'.
CheckpointState load_checkpoint(const std::string& dir, net::TemosNet& model, torch::optim::AdamW& optimizer,
                                const TrainOptions& o);
// The optimiser's state as bytes and back (rank 0 hands a resumed state to the other ranks).
std::string optimizer_bytes(torch::optim::AdamW& optimizer);
void load_optimizer_bytes(torch::optim::AdamW& optimizer, const std::string& bytes);

}  // namespace tv::training
