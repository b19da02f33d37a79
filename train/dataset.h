// dataset.h: the training set built from the Bandai Namco Research Motion Dataset (torch-free).
//
// Used by `temos-viz train` and `temos-viz eval` (app/train_cli.cpp), the trainer and the action
// recogniser (train/train.h, train/recognizer.h), and their tests.
//
// Pipeline: Bandai-Namco-Research-Motiondataset-N/data/*.bvh (30 fps, cm) -> tv::load_motion_file
// (retargeted onto the MMM 21 joints, TEMOS frame, 12.5 fps) -> TEMOS rifke features (unnormalised,
// with the heading change dim 61 wrapped into (-pi, pi], see dataset.cpp) of the clip and of its
// left/right mirror (tv::mirror_motion) -> mean/std over the TRAIN split
// (originals and mirrors pooled, since training sees both) -> one binary cache file, so that a
// training run starts in seconds instead of re-reading 500 MB of BVH.
//
// Labels: each clip's JSON {"content": i, "style": j} indexes cfg/content_label.txt and
// cfg/style_label.txt; the "dataset-N_" prefix is dropped, so "walk" and "run" of both datasets share
// one content label. The take number is the file name's trailing "_NNN".
//
// Split rule (deterministic, stratified, documented in the model card): a group is one take, i.e. one
// (dataset, content, style, take) BVH file together with its mirror. Within each (dataset, content),
// groups are ordered by split_hash64 of their file stem (below); the group of rank r goes to TEST
// when r % 10 == 3, to VAL when r % 10 == 7, else to TRAIN. So about 80/10/10 per content, every
// content with at least one clip has a training clip, and the assignment of a file never depends on
// which other files are present in other contents.
//
// Lengths: clips shorter than 10 frames (12.5 fps) are dropped; clips longer than 500 frames are cut
// into consecutive windows of at most 500 frames (each window >= 10 frames), as TEMOS trains on 10..500.
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "motion/features.h"

namespace tv {

enum class Split { kTrain = 0, kVal = 1, kTest = 2 };
const char* split_name(Split split);
// "train" / "val" / "test"; throws InputError naming `flag` otherwise.
Split parse_split(const std::string& name, const std::string& flag = "--split");

struct DatasetClip {
    std::string name;        // file stem, plus "#k" for the k-th window of a long clip
    int dataset = 0;         // 1 or 2
    std::string content;     // e.g. "walk-turn-left"
    std::string style;       // e.g. "elderly"
    int take = 0;
    Split split = Split::kTrain;
    Features features;       // unnormalised, 12.5 fps, T x 64
    Features mirrored;       // the same clip left/right mirrored (content label: mirror_content)
};

struct MotionDataset {
    std::vector<DatasetClip> clips;
    FeatureStats stats;               // TRAIN split only, originals + mirrors
    std::vector<std::string> sources; // the Bandai folders it was built from
    std::string signature;            // dataset_source_signature(sources) when built

    // Sorted content labels present in the dataset (mirrored labels included): class ids for the
    // action recogniser.
    std::vector<std::string> contents() const;
    // Indices of the clips of one split.
    std::vector<int> split_indices(Split split) const;
    long long total_frames(Split split) const;
};

// One epoch's clip list with the rare contents repeated: every content label with fewer than
// `min_per_content` of `clips` gets extra entries (its clips again, cycling through a shuffled copy)
// up to that count, but at most four times its own count; other clips appear once.
// min_per_content <= 0 returns `clips`. The length does not depend on `rng`. Not in the paper: Bandai dataset 1's contents have ~12 training clips each
// against ~240 for dataset 2's, and were not learnt without it.
std::vector<int> oversample_rare_contents(const MotionDataset& ds, const std::vector<int>& clips, int min_per_content,
                                          std::mt19937_64& rng);

// Clips whose content label starts with `prefix` ("wave" for the three hand waves; "bye" also takes
// "byebye") appear `times` times per epoch (--repeat-contents). Contents below
// --min-clips-per-content are topped up to that count anyway, so a repeat changes them only above it.
constexpr int kMaxContentRepeat = 100;
struct ContentRepeat {
    std::string prefix;
    int times = 1;
    bool matches(const std::string& content) const { return content.rfind(prefix, 0) == 0; }
};

// `clips` with the clips of each repeated content listed `times` times in all (a clip matching
// several prefixes takes the largest); order: the input, then the extra copies. Not in the paper:
// a content the model neglects (a hand that waves is a few dims of one arm) gets a larger share of
// the batches without dropping other clips.
std::vector<int> repeat_contents(const MotionDataset& ds, const std::vector<int>& clips,
                                 const std::vector<ContentRepeat>& repeats);

// Frames where a periodic motion is at the same point of its cycle, in the body's heading frame:
//   walks (every direction and turn), runs, dashes: where the left foot is furthest ahead of the
//     right one, the local maxima of (left ankle z' - right ankle z'), when its range exceeds 200
//     units (a stride: the slow sad and timid walks to the left part the feet by 250-300, and a
//     model trained without their cycles glides on them);
//   hand waves and goodbyes: the local maxima of the waving wrist's x' (the left one for both
//     hands; for "bye" and "byebye", which name no hand, the wrist that swings further), when its
//     range exceeds 60 units;
// only maxima in the top 30 % of the range count, and of a stride only the highest within 5 frames
// (slow strides wobble near their peak). Other contents, and clips without such a cycle,
// give none. Training windows that start there all begin at the same point of the cycle
// (TrainOptions::phase_align). `content` is the label that goes with `features` (mirror_content
// for the mirrored clip).
std::vector<int> cycle_start_frames(const Features& features, const std::string& content);

// The cycle length of such starts: the median distance between consecutive ones (frames); 0 for
// fewer than two starts.
int cycle_length_frames(const std::vector<int>& starts);

// Positions of frames [start, start + frames) on a time axis on which every cycle between the
// `starts` of cycle_start_frames lasts `reference` units (TrainOptions::phase_warp), counted from
// the window's first frame: within each gap between two starts, time runs linearly, and a gap of
// about n median cycles (a start the detector missed) counts n cycles; before the first start and
// after the last, time runs at the median cycle's rate. Empty (no warp) for fewer than two starts
// or when reference / median cycle lies outside [min_rate, max_rate], the rates a decoder tempo can
// take; each gap's rate is kept inside that range too (so the starts after a gap whose rate was
// clamped are off the multiples of `reference` by what the clamp took).
std::vector<float> cycle_warped_positions(const std::vector<int>& starts, int start, int frames, double reference,
                                          double min_rate, double max_rate);

// The split of one group under the rule above, given its rank within its (dataset, content).
Split split_for_rank(int rank);
// The split's ordering key: FNV-1a's xor-then-multiply by the 64-bit FNV prime 1099511628211, but
// starting from 1469598103934665603, which is the standard FNV offset basis with its last digit
// missing. It stays because the shipped default model's split was made with it; any fixed start
// value gives an equally good deterministic ordering.
uint64_t split_hash64(const std::string& text);

struct DatasetBuildOptions {
    int min_frames = 10;
    int max_frames = 500;
    int threads = 2;
    // Called after each file with (files done, files total); may be empty.
    std::function<void(int, int)> progress;
};

// The Bandai folders under `data`: `data` itself when it holds cfg/content_label.txt, otherwise its
// sub-folders that do (sorted). Throws InputError naming `data` when there is none.
std::vector<std::string> find_bandai_folders(const std::string& data);

// Reads every clip of the given Bandai folders and computes features and statistics.
// Throws InputError (naming the file) for unreadable or inconsistent input.
MotionDataset build_dataset(const std::vector<std::string>& bandai_folders, const DatasetBuildOptions& options = {});

// The cache file: "TVDSET1\n", a little-endian uint64 header length, a JSON header (clips, stats,
// sources, and a signature of the source files: names and sizes), then the float32 features.
void save_dataset_cache(const MotionDataset& dataset, const std::string& path);
MotionDataset load_dataset_cache(const std::string& path);
// Signature of the inputs (every BVH/JSON file name and size), stored in the cache to detect staleness.
std::string dataset_source_signature(const std::vector<std::string>& bandai_folders);

// What `train` and `eval` call: `data` is a Bandai folder or a folder of them. Uses the cache at
// `cache_path` when its signature matches (empty path: "<data>/.temos-viz-dataset.bin"), else builds
// and writes it (a cache that cannot be written is only a warning). `log` receives progress lines.
MotionDataset load_or_build_dataset(const std::string& data, const std::string& cache_path,
                                    const DatasetBuildOptions& options,
                                    const std::function<void(const std::string&)>& log = {});

}  // namespace tv
