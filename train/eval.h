// eval.h: the evaluation of a model bundle on a split of the Bandai Namco data (torch-free API).
//
// Used by `temos-viz eval` (app/train_cli.cpp), the model card (assets/MODEL_CARD.md holds the table
// this prints for the committed model) and the training smoke test.
//
// Protocol (the TEMOS paper's APE/AVE evaluation, with Bandai clips in place of KIT):
//   - each clip of the split gets ONE test sentence (a random training phrasing of its content and
//     style, fixed by the seed) and ONE held-out phrasing (train/sentences.h, never seen in training);
//   - generation uses the ground-truth duration (12.5 fps); APE/AVE compare at 12.5 fps, the rate of
//     both the model and our ground truth (no x8 upsampling: the Bandai ground truth was decimated to
//     12.5 fps by the importer, so comparing at 100 Hz would only interpolate both);
//   - rows: one random sample per text (sample 0 of seed S), and average / best / worst over N
//     samples (best and worst chosen per clip by root APE), for test sentences; one sample and the
//     average of N for held-out phrasings; three baselines: the static mean pose (the train-split mean
//     feature vector repeated, i.e. a body standing still at the origin), a random TRAIN motion with the
//     same content label (cut or held at its last frame to the ground-truth length), and one with
//     the same label and style (every test sentence names its style, so this is about what a model
//     whose samples spread like the real clips of their sentence would score);
//   - the one-sample root APE of each of the N sample indices: sample k of every text is drawn
//     from the same noise (seeded as the release seeds it), so the one-sample row is one draw for
//     the whole split, and their range says how much that row can move;
//   - diversity: the mean pairwise distance between the N samples of a text (motion/metrics.h),
//     averaged over texts; the same measure over N random same-label (and same-label, same-style)
//     training motions for reference;
//   - foot skating ratio (motion/foot_contact.h) of generated, real and baseline motions;
//   - body motion (motion/body_stats.h), overall and per content: limb speed (wrists and ankles
//     relative to the root) and its ratio generated / real over the same clips and durations, knee
//     flexion and pelvis height against real; for the test sentences, the held-out phrasings and
//     the MOTION PATH (each real motion encoded, decoded from the mean: how well the autoencoder
//     itself reproduces motion). APE of local joints stays small for a body that barely moves, so
//     these columns are what shows a glide; per content also the root's speed across the floor and
//     the root APE, which say where the table's root APE comes from;
//   - APE rows for the motion path and for the latent mean (z = mu, the centre of the text's
//     distribution): they tell a root path the model cannot reproduce or aim at from the spread of
//     its samples;
//   - semantic correctness: the action recogniser (train/recognizer.h), trained on the TRAIN split's
//     real motions (and mirrors), classifies the content label; its accuracy on the real motions of
//     the split, on motions generated from the test sentences and from the held-out phrasings, and
//     on the baselines; the same three accuracies per content label. The checks against the goal
//     (generated >= 0.8 x real) and the per-content table count all N samples of every text, since
//     one sample per text leaves a sampling error of about +-0.02 on 315 clips. The accuracy is the
//     mean over several recognisers (seeds 7, 8, ...), each trained on one thread whatever --threads
//     says, so that the table depends neither on --threads nor on one classifier's luck.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "train/dataset.h"
#include "motion/metrics.h"

namespace tv {

struct EvalOptions {
    std::string model;       // bundle dir
    std::string data;        // Bandai folder(s)
    std::string cache;       // dataset cache ("" : default)
    Split split = Split::kTest;
    int samples = 10;
    long long seed = 0;
    double fact = 1.0;       // z = mu + fact * sigma * eps (1: the paper's random draws)
    int threads = 2;
    int limit = 0;           // 0: every clip of the split
    int recognisers = 5;     // action recognisers averaged for the accuracy column
    std::string markdown;    // also write the table here ("" : no)
    std::string command_line;
};

// One row of the table.
struct EvalRow {
    std::string name;
    MetricColumns ape, ave;
    double foot_skating = 0;
    double accuracy = -1;    // recogniser accuracy; -1: not applicable
    double diversity = -1;   // -1: not applicable
};

// How much the bodies move and how they stand (motion/body_stats.h), averaged over clips (and over
// the N samples of each text): the measures that show a motion gliding with still limbs.
struct BodyRow {
    std::string name;
    double limb_speed = 0;         // units / s
    double knee_flexion_deg = 0;
    double pelvis_height = 0;      // units
    double root_speed = 0;         // units / s, across the floor
    double foot_skating = 0;
    double foot_skating_cleaned = 0;  // after tv::clean_feet (the --clean-feet option)
};

// Limb speed of one content's clips: real, and generated over real for each path.
struct ContentBody {
    std::string content;
    int clips = 0;
    double real_limb_speed = 0;
    double test_ratio = 0, held_out_ratio = 0, motion_path_ratio = 0;  // generated / real limb speed
    double test_knee_diff_deg = 0;                                       // test sentences - real
    // Where the root APE comes from: how fast the root travels (generated / real) and the root APE
    // (m) of the test sentences (all N samples) against a random same-label train motion's.
    double real_root_speed = 0;
    double test_root_speed_ratio = 0, motion_path_root_speed_ratio = 0;
    double test_root_ape = 0, baseline_root_ape = 0;
};

// The recogniser's accuracy for the clips of one content label.
struct ContentAccuracy {
    std::string content;
    int clips = 0;
    double real = 0, test_sentences = 0, held_out = 0;
};

struct EvalReport {
    std::vector<EvalRow> rows;
    std::vector<ContentAccuracy> per_content;  // sorted by label
    // Real, test sentences (all N), held-out phrasings (all N), the motion path (each real motion
    // encoded by the motion encoder and decoded from its mean), static mean pose.
    std::vector<BodyRow> body;
    std::vector<ContentBody> body_per_content;  // sorted by label
    double diversity_ratio = -1;               // test sentences' diversity / real same-label diversity
    double real_accuracy = 0;
    double real_foot_skating = 0;
    double recogniser_train_seconds = 0;
    int clips = 0;
    std::string table;       // what `temos-viz eval` prints
};

// Runs the whole evaluation. Throws InputError for a bad bundle or data.
EvalReport evaluate_model(const EvalOptions& options, const std::function<void(const std::string&)>& log);

}  // namespace tv
