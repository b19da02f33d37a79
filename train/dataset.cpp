// dataset.cpp: building, caching and loading the Bandai Namco training set (see dataset.h).
#include "train/dataset.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "train/sentences.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/import.h"

namespace fs = std::filesystem;

namespace tv {
namespace {

constexpr char kCacheMagic[] = "TVDSET1\n";  // 8 bytes
constexpr int kCacheVersion = 2;  // 2: dtheta wrapped (training_features)

std::vector<std::string> read_label_file(const std::string& path) {
    std::istringstream in(read_file(path));
    std::vector<std::string> labels;
    std::string line;
    while (std::getline(in, line)) {
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        if (!line.empty()) labels.push_back(strip_dataset_prefix(line));
    }
    if (labels.empty()) throw_input_error(path, 0, "no labels");
    return labels;
}

struct ClipSource {
    std::string bvh;
    std::string stem;
    int dataset = 0;
    std::string content, style;
    int take = 0;
};

int dataset_number(const std::string& folder) {
    const std::string name = fs::path(folder).lexically_normal().filename().string().empty()
                                 ? fs::path(folder).lexically_normal().parent_path().filename().string()
                                 : fs::path(folder).lexically_normal().filename().string();
    const size_t dash = name.find_last_of('-');
    if (dash != std::string::npos) {
        try {
            return std::stoi(name.substr(dash + 1));
        } catch (...) {
        }
    }
    return 0;
}

std::vector<ClipSource> list_sources(const std::string& folder) {
    const auto contents = read_label_file((fs::path(folder) / "cfg" / "content_label.txt").string());
    const auto styles = read_label_file((fs::path(folder) / "cfg" / "style_label.txt").string());
    const fs::path data = fs::path(folder) / "data";
    if (!fs::is_directory(data)) throw_input_error(data.string(), 0, "not a directory (expected the Bandai data/ folder)");
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(data))
        if (e.path().extension() == ".bvh") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw_input_error(data.string(), 0, "no .bvh files");
    const int number = dataset_number(folder);
    std::vector<ClipSource> out;
    for (const auto& f : files) {
        ClipSource s;
        s.bvh = f;
        s.stem = fs::path(f).stem().string();
        s.dataset = number;
        const std::string json_path = fs::path(f).replace_extension(".json").string();
        nlohmann::json j;
        try {
            j = nlohmann::json::parse(read_file(json_path));
        } catch (const nlohmann::json::exception& e) {
            throw_input_error(json_path, 0, std::string("invalid JSON: ") + e.what());
        }
        if (!j.contains("content") || !j.contains("style") || !j["content"].is_number_integer() ||
            !j["style"].is_number_integer())
            throw_input_error(json_path, 0, "expected {\"content\": int, \"style\": int}");
        const int ci = j["content"].get<int>(), si = j["style"].get<int>();
        if (ci < 0 || ci >= static_cast<int>(contents.size()))
            throw_input_error(json_path, 0, "content index " + std::to_string(ci) + " outside cfg/content_label.txt");
        if (si < 0 || si >= static_cast<int>(styles.size()))
            throw_input_error(json_path, 0, "style index " + std::to_string(si) + " outside cfg/style_label.txt");
        s.content = contents[ci];
        s.style = styles[si];
        const size_t u = s.stem.find_last_of('_');
        try {
            s.take = u == std::string::npos ? 0 : std::stoi(s.stem.substr(u + 1));
        } catch (...) {
            s.take = 0;
        }
        out.push_back(std::move(s));
    }
    return out;
}

// Forward features for training: motion_to_features with the heading change (dim 61) wrapped into
// (-pi, pi]. The release leaves it unwrapped, so a heading crossing +-pi gives a +-2 pi spike; on
// this data those spikes made dim 61's std 0.95 rad/frame while real turns are ~0.02, so after
// normalisation the network could not see (or learn) heading changes and generated walks drifted
// in circles. Wrapping changes no motion: the inverse only uses cos/sin of the cumulative sum.
Features training_features(const Motion& m) {
    Features f = motion_to_features(m);
    constexpr double kPi = 3.14159265358979323846;
    for (int t = 0; t < f.frames; ++t) {
        double d = f.at(t, kFeatDTheta);
        while (d > kPi) d -= 2 * kPi;
        while (d <= -kPi) d += 2 * kPi;
        f.at(t, kFeatDTheta) = static_cast<float>(d);
    }
    return f;
}


}  // namespace

const char* split_name(Split split) {
    switch (split) {
        case Split::kTrain: return "train";
        case Split::kVal: return "val";
        case Split::kTest: return "test";
    }
    return "?";
}

Split parse_split(const std::string& name, const std::string& flag) {
    if (name == "train") return Split::kTrain;
    if (name == "val") return Split::kVal;
    if (name == "test") return Split::kTest;
    throw InputError(flag + ": expected train, val or test, got '" + name + "'");
}

uint64_t split_hash64(const std::string& text) {
    uint64_t h = 1469598103934665603ull;
    for (const unsigned char c : text) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

Split split_for_rank(int rank) {
    if (rank % 10 == 3) return Split::kTest;
    if (rank % 10 == 7) return Split::kVal;
    return Split::kTrain;
}

std::vector<std::string> MotionDataset::contents() const {
    std::set<std::string> s;
    for (const auto& c : clips) {
        s.insert(c.content);
        s.insert(mirror_content(c.content));
    }
    return {s.begin(), s.end()};
}

std::vector<int> MotionDataset::split_indices(Split split) const {
    std::vector<int> out;
    for (size_t i = 0; i < clips.size(); ++i)
        if (clips[i].split == split) out.push_back(static_cast<int>(i));
    return out;
}

// A content with one or two clips (dance-short: one clip of 396 frames) would otherwise fill a large
// part of an epoch with copies of itself: memorised, and slow, since attention cost grows with length.
constexpr size_t kMaxOversampling = 4;

std::vector<int> oversample_rare_contents(const MotionDataset& ds, const std::vector<int>& clips, int min_per_content,
                                          std::mt19937_64& rng) {
    std::vector<int> out = clips;
    if (min_per_content <= 0) return out;
    std::map<std::string, std::vector<int>> by_content;
    for (int i : clips) by_content[ds.clips[i].content].push_back(i);
    for (auto& [content, members] : by_content) {
        std::shuffle(members.begin(), members.end(), rng);
        const size_t target = std::min(static_cast<size_t>(min_per_content), kMaxOversampling * members.size());
        for (size_t k = members.size(); k < target; ++k)
            out.push_back(members[k % members.size()]);
    }
    return out;
}

std::vector<int> repeat_contents(const MotionDataset& ds, const std::vector<int>& clips,
                                 const std::vector<ContentRepeat>& repeats) {
    std::vector<int> out = clips;
    for (int i : clips) {
        int times = 1;
        for (const auto& r : repeats)
            if (r.matches(ds.clips[i].content)) times = std::max(times, r.times);
        for (int k = 1; k < times; ++k) out.push_back(i);
    }
    return out;
}

long long MotionDataset::total_frames(Split split) const {
    long long n = 0;
    for (const auto& c : clips)
        if (c.split == split) n += c.features.frames;
    return n;
}

std::vector<std::string> find_bandai_folders(const std::string& data) {
    const auto is_bandai = [](const fs::path& p) { return fs::is_regular_file(p / "cfg" / "content_label.txt"); };
    if (!fs::exists(data)) throw InputError("--data: '" + data + "' does not exist");
    if (is_bandai(data)) return {data};
    std::vector<std::string> out;
    if (fs::is_directory(data))
        for (const auto& e : fs::directory_iterator(data))
            if (e.is_directory() && is_bandai(e.path())) out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    if (out.empty())
        throw InputError("--data: '" + data +
                         "' is neither a Bandai-Namco-Research-Motiondataset folder (with cfg/content_label.txt) "
                         "nor a folder containing some");
    return out;
}

MotionDataset build_dataset(const std::vector<std::string>& folders, const DatasetBuildOptions& options) {
    std::vector<ClipSource> sources;
    for (const auto& f : folders) {
        auto s = list_sources(f);
        sources.insert(sources.end(), s.begin(), s.end());
    }
    // Split assignment: rank by hash within (dataset, content).
    std::map<std::pair<int, std::string>, std::vector<int>> by_content;
    for (size_t i = 0; i < sources.size(); ++i) by_content[{sources[i].dataset, sources[i].content}].push_back(int(i));
    std::vector<Split> split(sources.size(), Split::kTrain);
    for (auto& [key, idx] : by_content) {
        std::sort(idx.begin(), idx.end(), [&](int a, int b) {
            const uint64_t ha = split_hash64(sources[a].stem), hb = split_hash64(sources[b].stem);
            return ha != hb ? ha < hb : sources[a].stem < sources[b].stem;
        });
        for (size_t r = 0; r < idx.size(); ++r) split[idx[r]] = split_for_rank(static_cast<int>(r));
    }

    // Import + features, in parallel (each file is independent).
    std::vector<std::vector<DatasetClip>> per_file(sources.size());
    std::atomic<int> next{0}, done{0};
    std::mutex mutex;
    std::string first_error;
    const auto worker = [&] {
        for (;;) {
            const int i = next++;
            if (i >= static_cast<int>(sources.size())) return;
            try {
                const ClipSource& s = sources[i];
                Motion m = load_motion_file(s.bvh);
                const Features f = training_features(m);
                const Features fm = training_features(mirror_motion(m));
                const int T = f.frames;
                std::vector<DatasetClip> clips;
                if (T >= options.min_frames) {
                    const int windows = (T + options.max_frames - 1) / options.max_frames;
                    for (int w = 0; w < windows; ++w) {
                        // Equal windows, so none falls under min_frames.
                        const int start = static_cast<int>(static_cast<long long>(T) * w / windows);
                        const int end = static_cast<int>(static_cast<long long>(T) * (w + 1) / windows);
                        if (end - start < options.min_frames) continue;
                        DatasetClip c;
                        c.name = windows > 1 ? s.stem + "#" + std::to_string(w) : s.stem;
                        c.dataset = s.dataset;
                        c.content = s.content;
                        c.style = s.style;
                        c.take = s.take;
                        c.split = split[i];
                        // Features of a window are recomputed from its joints so each window starts
                        // at the origin with its own floor, as a clip of that length would.
                        if (windows > 1) {
                            Motion part = make_motion(end - start, m.fps);
                            std::copy(m.joints.begin() + static_cast<size_t>(start) * kNumJoints,
                                      m.joints.begin() + static_cast<size_t>(end) * kNumJoints, part.joints.begin());
                            c.features = training_features(part);
                            c.mirrored = training_features(mirror_motion(part));
                        } else {
                            c.features = f;
                            c.mirrored = fm;
                        }
                        clips.push_back(std::move(c));
                    }
                }
                per_file[i] = std::move(clips);
            } catch (const std::exception& e) {
                std::lock_guard<std::mutex> lock(mutex);
                if (first_error.empty()) first_error = e.what();
                next = static_cast<int>(sources.size());
                return;
            }
            const int d = ++done;
            if (options.progress) {
                std::lock_guard<std::mutex> lock(mutex);
                options.progress(d, static_cast<int>(sources.size()));
            }
        }
    };
    std::vector<std::thread> threads;
    for (int t = 0; t < std::max(1, options.threads); ++t) threads.emplace_back(worker);
    for (auto& t : threads) t.join();
    if (!first_error.empty()) throw InputError(first_error);

    MotionDataset ds;
    ds.sources = folders;
    ds.signature = dataset_source_signature(folders);
    for (auto& v : per_file)
        for (auto& c : v) ds.clips.push_back(std::move(c));
    std::vector<Features> train;
    for (const auto& c : ds.clips)
        if (c.split == Split::kTrain) {
            train.push_back(c.features);
            train.push_back(c.mirrored);
        }
    if (train.empty()) throw InputError("--data: no training clips of 10 frames or more");
    ds.stats = compute_feature_stats(train);
    return ds;
}

std::string dataset_source_signature(const std::vector<std::string>& folders) {
    uint64_t h = split_hash64("v" + std::to_string(kCacheVersion));
    long long files = 0, bytes = 0;
    for (const auto& folder : folders) {
        std::vector<std::pair<std::string, uintmax_t>> entries;
        const fs::path data = fs::path(folder) / "data";
        if (!fs::is_directory(data)) continue;
        for (const auto& e : fs::directory_iterator(data))
            if (e.path().extension() == ".bvh" || e.path().extension() == ".json")
                entries.emplace_back(e.path().filename().string(), e.file_size());
        std::sort(entries.begin(), entries.end());
        for (const auto& [name, size] : entries) {
            h ^= split_hash64(name + ":" + std::to_string(size));
            h *= 1099511628211ull;
            ++files;
            bytes += static_cast<long long>(size);
        }
    }
    char buf[80];
    std::snprintf(buf, sizeof buf, "%016llx-%lld-%lld", static_cast<unsigned long long>(h), files, bytes);
    return buf;
}

void save_dataset_cache(const MotionDataset& ds, const std::string& path) {
    nlohmann::json header;
    header["version"] = kCacheVersion;
    header["sources"] = ds.sources;
    header["signature"] = ds.signature.empty() ? dataset_source_signature(ds.sources) : ds.signature;
    header["mean"] = std::vector<float>(ds.stats.mean.begin(), ds.stats.mean.end());
    header["std"] = std::vector<float>(ds.stats.std.begin(), ds.stats.std.end());
    nlohmann::json clips = nlohmann::json::array();
    for (const auto& c : ds.clips)
        clips.push_back({{"name", c.name}, {"dataset", c.dataset}, {"content", c.content}, {"style", c.style},
                         {"take", c.take}, {"split", split_name(c.split)}, {"frames", c.features.frames}});
    header["clips"] = clips;
    const std::string h = header.dump();
    std::string bytes(kCacheMagic, 8);
    const uint64_t n = h.size();
    for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<char>((n >> (8 * i)) & 0xff));
    bytes += h;
    for (const auto& c : ds.clips) {
        bytes.append(reinterpret_cast<const char*>(c.features.values.data()), c.features.values.size() * sizeof(float));
        bytes.append(reinterpret_cast<const char*>(c.mirrored.values.data()), c.mirrored.values.size() * sizeof(float));
    }
    write_file_atomically(path, bytes);
}

MotionDataset load_dataset_cache(const std::string& path) {
    const std::string bytes = read_file(path);
    if (bytes.size() < 16 || bytes.compare(0, 8, kCacheMagic) != 0) throw_input_error(path, 0, "not a temos-viz dataset cache");
    uint64_t n = 0;
    for (int i = 0; i < 8; ++i) n |= static_cast<uint64_t>(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
    if (n > bytes.size() - 16) throw_input_error(path, 0, "truncated header");
    nlohmann::json header;
    try {
        header = nlohmann::json::parse(bytes.substr(16, n));
    } catch (const nlohmann::json::exception& e) {
        throw_input_error(path, 0, std::string("corrupt header: ") + e.what());
    }
    MotionDataset ds;
    try {
        if (header.at("version").get<int>() != kCacheVersion) throw_input_error(path, 0, "cache version differs");
        ds.sources = header.at("sources").get<std::vector<std::string>>();
        ds.signature = header.at("signature").get<std::string>();
        const auto mean = header.at("mean").get<std::vector<float>>();
        const auto sd = header.at("std").get<std::vector<float>>();
        if (mean.size() != kNumFeatures || sd.size() != kNumFeatures) throw_input_error(path, 0, "bad statistics");
        std::copy(mean.begin(), mean.end(), ds.stats.mean.begin());
        std::copy(sd.begin(), sd.end(), ds.stats.std.begin());
        size_t offset = 16 + n;
        for (const auto& jc : header.at("clips")) {
            DatasetClip c;
            c.name = jc.at("name").get<std::string>();
            c.dataset = jc.at("dataset").get<int>();
            c.content = jc.at("content").get<std::string>();
            c.style = jc.at("style").get<std::string>();
            c.take = jc.at("take").get<int>();
            c.split = parse_split(jc.at("split").get<std::string>(), path);
            const int T = jc.at("frames").get<int>();
            const size_t count = static_cast<size_t>(T) * kNumFeatures * sizeof(float);
            if (T <= 0 || offset + 2 * count > bytes.size()) throw_input_error(path, 0, "truncated data at clip " + c.name);
            c.features = make_features(T);
            c.mirrored = make_features(T);
            std::memcpy(c.features.values.data(), bytes.data() + offset, count);
            std::memcpy(c.mirrored.values.data(), bytes.data() + offset + count, count);
            offset += 2 * count;
            ds.clips.push_back(std::move(c));
        }
        if (offset != bytes.size()) throw_input_error(path, 0, "trailing bytes after the last clip");
    } catch (const nlohmann::json::exception& e) {
        throw_input_error(path, 0, std::string("corrupt header: ") + e.what());
    }
    return ds;
}

MotionDataset load_or_build_dataset(const std::string& data, const std::string& cache_path,
                                    const DatasetBuildOptions& options,
                                    const std::function<void(const std::string&)>& log) {
    const auto folders = find_bandai_folders(data);
    const std::string cache = cache_path.empty() ? (fs::path(data) / ".temos-viz-dataset.bin").string() : cache_path;
    const std::string signature = dataset_source_signature(folders);
    if (fs::is_regular_file(cache)) {
        try {
            MotionDataset ds = load_dataset_cache(cache);
            if (ds.sources == folders && ds.signature == signature) {
                if (log) log("dataset: loaded cache " + cache);
                return ds;
            }
            if (log) log("dataset: cache " + cache + " is stale; rebuilding");
        } catch (const std::exception& e) {
            if (log) log(std::string("dataset: ignoring unreadable cache (") + e.what() + ")");
        }
    }
    DatasetBuildOptions opts = options;
    int last_pct = -1;
    if (!opts.progress && log)
        opts.progress = [&](int done, int total) {
            const int pct = 100 * done / total;
            if (pct / 10 != last_pct / 10 || done == total) {
                last_pct = pct;
                log("dataset: imported " + std::to_string(done) + "/" + std::to_string(total) + " files");
            }
        };
    MotionDataset ds = build_dataset(folders, opts);
    try {
        save_dataset_cache(ds, cache);
        if (log) log("dataset: wrote cache " + cache);
    } catch (const std::exception& e) {
        if (log) log(std::string("dataset: warning: could not write the cache: ") + e.what());
    }
    return ds;
}

int cycle_length_frames(const std::vector<int>& starts) {
    if (starts.size() < 2) return 0;
    std::vector<int> gaps;
    for (size_t i = 1; i < starts.size(); ++i) gaps.push_back(starts[i] - starts[i - 1]);
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<long>(gaps.size() / 2), gaps.end());
    return gaps[gaps.size() / 2];
}

std::vector<float> cycle_warped_positions(const std::vector<int>& starts, int start, int frames, double reference,
                                          double min_rate, double max_rate) {
    const int median = cycle_length_frames(starts);
    if (median <= 0 || frames <= 0) return {};
    const double median_rate = reference / median;
    if (median_rate < min_rate || median_rate > max_rate) return {};
    // Warped time of each start (the first at 0), then of any frame by linear interpolation.
    std::vector<double> knots(starts.size(), 0.0);
    for (size_t k = 1; k < starts.size(); ++k) {
        const int gap = starts[k] - starts[k - 1];
        const double cycles = std::max(1.0, std::round(static_cast<double>(gap) / median));
        knots[k] = knots[k - 1] + std::clamp(cycles * reference / gap, min_rate, max_rate) * gap;
    }
    const auto warped = [&](int t) {
        if (t <= starts.front()) return knots.front() - (starts.front() - t) * median_rate;
        if (t >= starts.back()) return knots.back() + (t - starts.back()) * median_rate;
        const size_t k = static_cast<size_t>(std::upper_bound(starts.begin(), starts.end(), t) - starts.begin());
        const double u = static_cast<double>(t - starts[k - 1]) / (starts[k] - starts[k - 1]);
        return knots[k - 1] + u * (knots[k] - knots[k - 1]);
    };
    std::vector<float> out(static_cast<size_t>(frames));
    const double origin = warped(start);
    for (int t = 0; t < frames; ++t) out[static_cast<size_t>(t)] = static_cast<float>(warped(start + t) - origin);
    return out;
}

namespace {

// The wrist whose sideways (x') swing times a wave: the named hand, the left one for both hands, and
// for goodbyes, whose label does not say the hand (a mirrored clip waves with the other one), the
// wrist that swings further.
int waving_wrist(const Features& f, const std::string& content) {
    if (content == "wave-right-hand") return kRW;
    if (content == "wave-left-hand" || content == "wave-both-hands") return kLW;
    const auto sideways_range = [&](int wrist) {
        const int x = local_feature_dim(wrist);
        float lo = f.at(0, x), hi = lo;
        for (int t = 1; t < f.frames; ++t) lo = std::min(lo, f.at(t, x)), hi = std::max(hi, f.at(t, x));
        return hi - lo;
    };
    return sideways_range(kRW) > sideways_range(kLW) ? kRW : kLW;
}

}  // namespace

std::vector<int> cycle_start_frames(const Features& f, const std::string& content) {
    if (f.frames < 3) return {};
    const auto coordinate = [](int joint, int axis) { return local_feature_dim(joint) + axis; };
    std::vector<double> signal(static_cast<size_t>(f.frames));
    double min_range = 0;
    int peak_radius = 1;
    if (content.rfind("walk", 0) == 0 || content == "run" || content == "dash") {
        for (int t = 0; t < f.frames; ++t) signal[t] = f.at(t, coordinate(kLA, 2)) - f.at(t, coordinate(kRA, 2));
        min_range = 200;
        // Slow strides wobble near their peak (the sad walk to the left has two maxima 4-5 frames
        // apart in several strides), and each would count as a cycle; the quickest strides, of the
        // dashes, last 7 frames or more.
        peak_radius = 5;
    } else if (content.rfind("wave-", 0) == 0 || content == "bye" || content == "byebye") {
        const int wrist = waving_wrist(f, content);
        for (int t = 0; t < f.frames; ++t) signal[t] = f.at(t, coordinate(wrist, 0));
        min_range = 60;
    } else {
        return {};
    }
    std::vector<int> starts;
    const auto [lo, hi] = std::minmax_element(signal.begin(), signal.end());
    if (*hi - *lo < min_range) return starts;
    const double top = *lo + 0.7 * (*hi - *lo);
    // A start is the highest point within peak_radius frames: no higher one before it, none as high after.
    const auto is_peak = [&](int t) {
        for (int u = std::max(0, t - peak_radius); u < t; ++u)
            if (signal[u] > signal[t]) return false;
        for (int u = t + 1; u <= std::min(f.frames - 1, t + peak_radius); ++u)
            if (signal[u] >= signal[t]) return false;
        return true;
    };
    for (int t = 1; t + 1 < f.frames; ++t)
        if (signal[t] > top && is_peak(t)) starts.push_back(t);
    return starts;
}

}  // namespace tv
