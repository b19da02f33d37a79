// eval.cpp: `temos-viz eval` (see eval.h for the protocol). Torch-free: the model runs behind
// model/temos.h, the recogniser behind train/recognizer.h.
#include "train/eval.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <sstream>

#include "train/recognizer.h"
#include "train/sentences.h"
#include "model/temos.h"
#include "motion/body_stats.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/foot_cleanup.h"
#include "motion/foot_contact.h"

namespace tv {
namespace {

constexpr int kRecogniserThreads = 1;
constexpr uint64_t kFirstRecogniserSeed = 7;

// Deterministic per-clip generator: the same clip gets the same sentences for a seed, whatever the
// --limit or the order.
std::mt19937_64 clip_rng(long long seed, const std::string& name, uint64_t salt) {
    return std::mt19937_64(split_hash64(name) ^ (static_cast<uint64_t>(seed) * 0x9E3779B97F4A7C15ULL) ^ salt);
}

// A motion held at its last frame (or cut) to exactly `frames` frames.
Motion fit_length(const Motion& m, int frames) {
    Motion out = make_motion(frames, m.fps);
    for (int t = 0; t < frames; ++t) {
        const int src = std::min(t, m.frames() - 1);
        for (int j = 0; j < kNumJoints; ++j) out.at(t, j) = m.at(src, j);
    }
    return out;
}

// n train clips drawn at random (with replacement) from `pool`, each fitted to `frames`.
std::vector<Motion> random_train_motions(const MotionDataset& ds, const std::vector<int>& pool, int n, int frames,
                                         std::mt19937_64& rng) {
    std::vector<Motion> out;
    for (int s = 0; s < n; ++s) {
        const DatasetClip& r = ds.clips[pool[std::uniform_int_distribution<size_t>(0, pool.size() - 1)(rng)]];
        out.push_back(fit_length(features_to_motion(r.features), frames));
    }
    return out;
}

std::vector<const Motion*> pointers_of(const std::vector<Motion>& motions) {
    std::vector<const Motion*> out;
    for (const auto& m : motions) out.push_back(&m);
    return out;
}

double mean_of(const std::vector<double>& v) {
    if (v.empty()) return 0;
    double s = 0;
    for (double x : v) s += x;
    return s / v.size();
}

std::string fmt(double v, int prec = 3) {
    if (v < 0) return "-";
    char b[32];
    std::snprintf(b, sizeof b, "%.*f", prec, v);
    return b;
}

std::string render_table(const EvalReport& r, const std::string& header, bool markdown) {
    std::ostringstream s;
    if (markdown) {
        s << header << "\n\n";
        s << "| | APE root | APE traj | APE mean local | APE mean global | AVE root | AVE traj | AVE mean local | AVE "
             "mean global | foot skating | action accuracy | diversity |\n";
        s << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const auto& row : r.rows)
            s << "| " << row.name << " | " << fmt(row.ape.root) << " | " << fmt(row.ape.traj) << " | "
              << fmt(row.ape.mean_local) << " | " << fmt(row.ape.mean_global) << " | " << fmt(row.ave.root) << " | "
              << fmt(row.ave.traj) << " | " << fmt(row.ave.mean_local) << " | " << fmt(row.ave.mean_global) << " | "
              << fmt(row.foot_skating) << " | " << fmt(row.accuracy) << " | " << fmt(row.diversity) << " |\n";
        return s.str();
    }
    s << header << "\n";
    char line[512];
    std::snprintf(line, sizeof line, "%-46s %-31s %-31s %6s %6s %6s\n", "", "APE (m)", "AVE (m)", "foot", "action",
                  "diver-");
    s << line;
    std::snprintf(line, sizeof line, "%-46s %7s %7s %7s %7s %7s %7s %7s %7s %6s %6s %6s\n", "", "root", "traj", "local",
                  "global", "root", "traj", "local", "global", "skate", "acc.", "sity");
    s << line;
    for (const auto& row : r.rows) {
        std::snprintf(line, sizeof line, "%-46s %7s %7s %7s %7s %7s %7s %7s %7s %6s %6s %6s\n", row.name.c_str(),
                      fmt(row.ape.root).c_str(), fmt(row.ape.traj).c_str(), fmt(row.ape.mean_local).c_str(),
                      fmt(row.ape.mean_global).c_str(), fmt(row.ave.root).c_str(), fmt(row.ave.traj).c_str(),
                      fmt(row.ave.mean_local).c_str(), fmt(row.ave.mean_global).c_str(), fmt(row.foot_skating).c_str(),
                      fmt(row.accuracy).c_str(), fmt(row.diversity).c_str());
        s << line;
    }
    return s.str();
}

std::vector<ContentAccuracy> per_content_accuracy(const std::vector<std::string>& contents,
                                                  const std::vector<double>& real_ok, const std::vector<double>& gen_ok,
                                                  const std::vector<double>& held_ok) {
    std::map<std::string, ContentAccuracy> by_label;
    for (size_t i = 0; i < contents.size(); ++i) {
        ContentAccuracy& a = by_label[contents[i]];
        a.content = contents[i];
        a.clips += 1;
        a.real += real_ok[i];
        a.test_sentences += gen_ok[i];
        a.held_out += held_ok[i];
    }
    std::vector<ContentAccuracy> out;
    for (auto& [label, a] : by_label) {
        a.real /= a.clips;
        a.test_sentences /= a.clips;
        a.held_out /= a.clips;
        out.push_back(a);
    }
    return out;
}

// Which contents the model gets right: the recogniser's accuracy per content label.
std::string render_per_content(const std::vector<ContentAccuracy>& rows, bool markdown) {
    std::ostringstream s;
    char line[256];
    if (markdown) {
        s << "| content | clips | real | test sentences | held-out phrasings |\n|---|---|---|---|---|\n";
        for (const auto& a : rows)
            s << "| " << a.content << " | " << a.clips << " | " << fmt(a.real, 2) << " | " << fmt(a.test_sentences, 2)
              << " | " << fmt(a.held_out, 2) << " |\n";
        return s.str();
    }
    s << "action accuracy per content label (real / test sentences / held-out phrasings, all samples):\n";
    for (size_t i = 0; i < rows.size(); ++i) {
        const auto& a = rows[i];
        std::snprintf(line, sizeof line, "  %-20s %3d clips %5.2f %5.2f %5.2f%s", a.content.c_str(), a.clips, a.real,
                      a.test_sentences, a.held_out, i % 2 == 1 || i + 1 == rows.size() ? "\n" : "   ");
        s << line;
    }
    return s.str();
}

// Body statistics of each clip, averaged over its motions (the N samples of a text, or one motion).
std::vector<BodyRow> clip_body_rows(const std::vector<std::vector<const Motion*>>& per_clip) {
    std::vector<BodyRow> rows;
    for (const auto& motions : per_clip) {
        BodyRow clip;
        for (const Motion* m : motions) {
            const BodyStats b = body_stats(*m);
            clip.limb_speed += b.limb_speed / motions.size();
            clip.knee_flexion_deg += b.knee_flexion_deg / motions.size();
            clip.pelvis_height += b.pelvis_height / motions.size();
            clip.root_speed += b.root_speed / motions.size();
            clip.foot_skating += foot_skating_ratio(*m) / motions.size();
            clip.foot_skating_cleaned += foot_skating_ratio(clean_feet(*m)) / motions.size();
        }
        rows.push_back(clip);
    }
    return rows;
}

// The mean of the clips' rows.
BodyRow mean_body_row(const std::string& name, const std::vector<BodyRow>& clips) {
    BodyRow row;
    row.name = name;
    for (const BodyRow& clip : clips) {
        row.limb_speed += clip.limb_speed / clips.size();
        row.knee_flexion_deg += clip.knee_flexion_deg / clips.size();
        row.pelvis_height += clip.pelvis_height / clips.size();
        row.root_speed += clip.root_speed / clips.size();
        row.foot_skating += clip.foot_skating / clips.size();
        row.foot_skating_cleaned += clip.foot_skating_cleaned / clips.size();
    }
    return row;
}

// Per content label, from the clips' rows of each set (all in clip order).
std::vector<ContentBody> body_per_content(const std::vector<std::string>& contents, const std::vector<BodyRow>& real,
                                          const std::vector<BodyRow>& test, const std::vector<BodyRow>& held,
                                          const std::vector<BodyRow>& motion_path) {
    struct Sums {
        int clips = 0;
        double real = 0, test = 0, held = 0, path = 0, knee_diff = 0;
        double real_root = 0, test_root = 0, path_root = 0;
    };
    std::map<std::string, Sums> by_label;
    for (size_t i = 0; i < contents.size(); ++i) {
        Sums& a = by_label[contents[i]];
        a.clips += 1;
        a.real += real[i].limb_speed;
        a.test += test[i].limb_speed;
        a.held += held[i].limb_speed;
        a.path += motion_path[i].limb_speed;
        a.knee_diff += test[i].knee_flexion_deg - real[i].knee_flexion_deg;
        a.real_root += real[i].root_speed;
        a.test_root += test[i].root_speed;
        a.path_root += motion_path[i].root_speed;
    }
    std::vector<ContentBody> out;
    for (const auto& [label, a] : by_label) {
        ContentBody c;
        c.content = label;
        c.clips = a.clips;
        c.real_limb_speed = a.real / a.clips;
        const double real_speed = std::max(a.real, 1e-9);
        c.test_ratio = a.test / real_speed;
        c.held_out_ratio = a.held / real_speed;
        c.motion_path_ratio = a.path / real_speed;
        c.test_knee_diff_deg = a.knee_diff / a.clips;
        c.real_root_speed = a.real_root / a.clips;
        const double real_root = std::max(a.real_root, 1e-9);
        c.test_root_speed_ratio = a.test_root / real_root;
        c.motion_path_root_speed_ratio = a.path_root / real_root;
        out.push_back(c);
    }
    return out;
}

// Root APE per content label, pooled over the clips' (ground truth, motion) pairs; in the order of
// `rows` (sorted by label).
void add_root_ape_per_content(const std::vector<std::string>& contents, const std::vector<Motion>& gt,
                              const std::vector<std::vector<const Motion*>>& samples,
                              const std::vector<Motion>& baseline, std::vector<ContentBody>& rows) {
    for (ContentBody& c : rows) {
        std::vector<std::pair<const Motion*, const Motion*>> gen, base;
        for (size_t i = 0; i < contents.size(); ++i) {
            if (contents[i] != c.content) continue;
            for (const Motion* m : samples[i]) gen.emplace_back(&gt[i], m);
            base.emplace_back(&gt[i], &baseline[i]);
        }
        c.test_root_ape = compute_metrics(gen).ape.root;
        c.baseline_root_ape = compute_metrics(base).ape.root;
    }
}

std::string render_body(const EvalReport& r, bool markdown) {
    std::ostringstream s;
    const BodyRow& real = r.body[0];
    const auto ratio = [&](const BodyRow& b) { return b.limb_speed / std::max(real.limb_speed, 1e-9); };
    const auto root_ratio = [&](const BodyRow& b) { return b.root_speed / std::max(real.root_speed, 1e-9); };
    char line[512];
    if (markdown) {
        s << "| | limb speed (units/s) | / real | knee flexion (deg) | - real | pelvis height (units) | - real | foot "
             "skating | with --clean-feet | root speed (units/s) | / real |\n"
             "|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const auto& b : r.body) {
            std::snprintf(line, sizeof line,
                          "| %s | %.0f | %.2f | %.1f | %+.1f | %.0f | %+.0f | %.3f | %.3f | %.0f | %.2f |\n",
                          b.name.c_str(), b.limb_speed, ratio(b), b.knee_flexion_deg,
                          b.knee_flexion_deg - real.knee_flexion_deg, b.pelvis_height,
                          b.pelvis_height - real.pelvis_height, b.foot_skating, b.foot_skating_cleaned, b.root_speed,
                          root_ratio(b));
            s << line;
        }
        s << "\n| content | clips | real limb speed | test sentences / real | held-out / real | motion path / real | "
             "knee flexion - real (deg) |\n|---|---|---|---|---|---|---|\n";
        for (const auto& c : r.body_per_content) {
            std::snprintf(line, sizeof line, "| %s | %d | %.0f | %.2f | %.2f | %.2f | %+.1f |\n", c.content.c_str(),
                          c.clips, c.real_limb_speed, c.test_ratio, c.held_out_ratio, c.motion_path_ratio,
                          c.test_knee_diff_deg);
            s << line;
        }
        s << "\n| content | clips | real root speed (units/s) | test sentences / real | motion path / real | root "
             "APE (m), test sentences | random same-label train motion |\n|---|---|---|---|---|---|---|\n";
        for (const auto& c : r.body_per_content) {
            std::snprintf(line, sizeof line, "| %s | %d | %.0f | %.2f | %.2f | %.3f | %.3f |\n", c.content.c_str(),
                          c.clips, c.real_root_speed, c.test_root_speed_ratio, c.motion_path_root_speed_ratio,
                          c.test_root_ape, c.baseline_root_ape);
            s << line;
        }
        return s.str();
    }
    s << "body motion (limb speed: wrists and ankles relative to the root, MMM units/s; ratios and differences "
         "against the real motions of the same clips and durations):\n";
    std::snprintf(line, sizeof line, "%-44s %8s %6s %8s %6s %8s %6s %6s %8s %6s %6s\n", "", "limb", "/ real", "knee",
                  "- real", "pelvis", "- real", "foot", "cleaned", "root", "/ real");
    s << line;
    std::snprintf(line, sizeof line, "%-44s %8s %6s %8s %6s %8s %6s %6s %8s %6s %6s\n", "", "speed", "", "flex.deg", "",
                  "height", "", "skate", "skate", "speed", "");
    s << line;
    for (const auto& b : r.body) {
        std::snprintf(line, sizeof line, "%-44s %8.0f %6.2f %8.1f %+6.1f %8.0f %+6.0f %6.3f %8.3f %6.0f %6.2f\n",
                      b.name.c_str(), b.limb_speed, ratio(b), b.knee_flexion_deg,
                      b.knee_flexion_deg - real.knee_flexion_deg, b.pelvis_height, b.pelvis_height - real.pelvis_height,
                      b.foot_skating, b.foot_skating_cleaned, b.root_speed, root_ratio(b));
        s << line;
    }
    s << "limb speed per content label (real units/s; test sentences / held-out / motion path over real; knee "
         "flexion of test sentences - real, deg):\n";
    for (size_t i = 0; i < r.body_per_content.size(); ++i) {
        const auto& c = r.body_per_content[i];
        std::snprintf(line, sizeof line, "  %-20s %3d clips %5.0f %5.2f %5.2f %5.2f %+5.1f%s", c.content.c_str(),
                      c.clips, c.real_limb_speed, c.test_ratio, c.held_out_ratio, c.motion_path_ratio,
                      c.test_knee_diff_deg, i % 2 == 1 || i + 1 == r.body_per_content.size() ? "\n" : "   ");
        s << line;
    }
    s << "root path per content label (real root speed across the floor, units/s; test sentences / motion path over "
         "real; root APE (m) of the test sentences, all samples / a random same-label train motion):\n";
    for (size_t i = 0; i < r.body_per_content.size(); ++i) {
        const auto& c = r.body_per_content[i];
        std::snprintf(line, sizeof line, "  %-20s %3d clips %5.0f %5.2f %5.2f %5.3f %5.3f%s", c.content.c_str(),
                      c.clips, c.real_root_speed, c.test_root_speed_ratio, c.motion_path_root_speed_ratio,
                      c.test_root_ape, c.baseline_root_ape,
                      i % 2 == 1 || i + 1 == r.body_per_content.size() ? "\n" : "   ");
        s << line;
    }
    return s.str();
}

// The aims of the body-motion columns, as one line.
std::string body_aims(const EvalReport& r) {
    const BodyRow& real = r.body[0];
    const BodyRow& test = r.body[1];
    const BodyRow& path = r.body[3];
    double walk = -1, run = -1, lowest = 1e9;
    std::string lowest_label;
    for (const auto& c : r.body_per_content) {
        if (c.content == "walk") walk = c.test_ratio;
        if (c.content == "run") run = c.test_ratio;
        if (c.test_ratio < lowest) {
            lowest = c.test_ratio;
            lowest_label = c.content;
        }
    }
    const double path_ratio = path.limb_speed / std::max(real.limb_speed, 1e-9);
    const double knee = test.knee_flexion_deg - real.knee_flexion_deg;
    const double test_ratio = test.limb_speed / std::max(real.limb_speed, 1e-9);
    char line[768];
    std::snprintf(line, sizeof line,
                  "body checks: limb speed generated/real %.2f overall, walk %s, run %s (>= 0.8), lowest %.2f (%s; >= "
                  "0.6); motion path %.2f (>= 0.9); knee flexion %+.1f deg (within 5); foot skating %.3f (<= 0.08; "
                  "%.3f with --clean-feet); diversity ratio to real same-label %s\n",
                  test_ratio, fmt(walk, 2).c_str(), fmt(run, 2).c_str(), lowest, lowest_label.c_str(), path_ratio, knee,
                  test.foot_skating, test.foot_skating_cleaned, fmt(r.diversity_ratio, 2).c_str());
    return line;
}

}  // namespace

EvalReport evaluate_model(const EvalOptions& o, const std::function<void(const std::string&)>& log_fn) {
    const auto log = [&](const std::string& s) {
        if (log_fn) log_fn(s);
    };
    if (o.samples < 1 || o.samples > 100) throw InputError("--samples: expected 1..100");
    if (!(o.fact >= 0 && o.fact <= 10)) throw InputError("--fact: expected 0..10");
    if (!o.markdown.empty()) check_output_path(o.markdown);
    const auto t0 = std::chrono::steady_clock::now();
    // The model first: a broken bundle must fail before minutes of importing and a cache written.
    TemosParams params = temos_default_params();
    params.threads = o.threads;
    auto model = Temos::load(o.model, params);
    log("model: " + model->summary());
    DatasetBuildOptions build;
    const MotionDataset ds = load_or_build_dataset(o.data, o.cache, build, log);

    std::vector<int> clips = ds.split_indices(o.split);
    if (o.limit > 0 && static_cast<int>(clips.size()) > o.limit) clips.resize(o.limit);
    if (clips.empty()) throw InputError("--split: no clips in the " + std::string(split_name(o.split)) + " split");
    std::map<std::string, std::vector<int>> train_by_content;
    std::map<std::pair<std::string, std::string>, std::vector<int>> train_by_content_style;
    for (int i : ds.split_indices(Split::kTrain)) {
        train_by_content[ds.clips[i].content].push_back(i);
        train_by_content_style[{ds.clips[i].content, ds.clips[i].style}].push_back(i);
    }

    // Static mean pose: the train mean features with zero velocity and heading change, repeated.
    const auto static_pose = [&](int frames) {
        Features f = make_features(frames);
        for (int t = 0; t < frames; ++t)
            for (int d = 0; d < kNumFeatures; ++d)
                f.at(t, d) = (d == kFeatDTheta || d == kFeatVelX || d == kFeatVelZ) ? 0.0f : ds.stats.mean[d];
        return features_to_motion(f);
    };

    const int N = o.samples;
    std::vector<Motion> gt, gen1, held, stat, retr, motion_path, latent_mean;
    std::vector<std::vector<Motion>> samples, held_samples;
    std::vector<std::vector<Motion>> retr_n;  // N random same-label train motions, for reference diversity
    // Random train motions of the clip's label and style: every test sentence names its style, so
    // these are drawn as a model whose samples spread like the real clips of the sentence would be.
    std::vector<Motion> retr_style;
    std::vector<std::vector<Motion>> retr_style_n;
    int unstyled = 0;  // clips whose style has no train clip of their content: drawn same-label
    std::vector<std::string> contents;
    long long frames = 0;
    size_t unknown_words = 0;
    for (size_t k = 0; k < clips.size(); ++k) {
        const DatasetClip& c = ds.clips[clips[k]];
        const int T = c.features.frames;
        frames += T;
        contents.push_back(c.content);
        gt.push_back(features_to_motion(c.features));
        auto rng = clip_rng(o.seed, c.name, 1);
        const std::string sentence = random_sentence(c.content, c.style, PhrasingSet::kTrain, rng);
        const std::string held_sentence = random_sentence(c.content, c.style, PhrasingSet::kHeldOut, rng);
        unknown_words += model->tokenize(held_sentence).unknown_words.size();
        GenerateOptions g;
        g.frames = T;
        g.seed = o.seed;
        g.samples = N;
        g.fact = o.fact;
        Generation test = model->generate(sentence, g);
        samples.push_back(std::move(test.motions));
        gen1.push_back(samples.back()[0]);
        held_samples.push_back(model->generate(held_sentence, g).motions);
        held.push_back(held_samples.back()[0]);
        // The centre of the same encoding's distribution (z = mu), without encoding the text again.
        latent_mean.push_back(model->decode({test.text.latent.mu}, T)[0]);
        stat.push_back(static_pose(T));
        motion_path.push_back(model->decode({model->encode_motion(gt.back()).mu}, T)[0]);
        const auto& pool = train_by_content.at(c.content);
        std::vector<Motion> rn = random_train_motions(ds, pool, N, T, rng);
        retr.push_back(rn[0]);
        retr_n.push_back(std::move(rn));
        const auto styled = train_by_content_style.find({c.content, c.style});
        unstyled += styled == train_by_content_style.end();
        std::vector<Motion> rs =
            random_train_motions(ds, styled != train_by_content_style.end() ? styled->second : pool, N, T, rng);
        retr_style.push_back(rs[0]);
        retr_style_n.push_back(std::move(rs));
        if ((k + 1) % 50 == 0 || k + 1 == clips.size())
            log("eval: generated for " + std::to_string(k + 1) + "/" + std::to_string(clips.size()) + " clips");
    }
    if (unknown_words) log("eval: note: " + std::to_string(unknown_words) + " held-out words were not in the vocabulary");

    const auto pairs_of = [&](const std::vector<Motion>& m) {
        std::vector<std::pair<const Motion*, const Motion*>> p;
        for (size_t i = 0; i < m.size(); ++i) p.emplace_back(&gt[i], &m[i]);
        return p;
    };
    const auto skating = [](const std::vector<Motion>& m) {
        std::vector<double> v;
        for (const auto& x : m) v.push_back(foot_skating_ratio(x));
        return mean_of(v);
    };
    // Over every sample of every clip.
    const auto skating_all = [](const std::vector<std::vector<Motion>>& per_clip) {
        std::vector<double> v;
        for (const auto& samples_of_clip : per_clip)
            for (const auto& x : samples_of_clip) v.push_back(foot_skating_ratio(x));
        return mean_of(v);
    };

    // Several recognisers with different seeds, each trained with a fixed thread count: one small
    // classifier's accuracy on generated (out-of-distribution) motions swings by several points with
    // its seed or --threads, more than the differences between models this table should show.
    std::vector<ActionRecognizer> recognisers;
    double recogniser_seconds = 0;
    for (int k = 0; k < o.recognisers; ++k) {
        log("eval: training action recogniser " + std::to_string(k + 1) + "/" + std::to_string(o.recognisers) +
            " on the train split");
        RecognizerOptions ro;
        ro.threads = kRecogniserThreads;
        ro.seed = kFirstRecogniserSeed + static_cast<uint64_t>(k);
        recognisers.push_back(ActionRecognizer::train(ds, ro, log));
        recogniser_seconds += recognisers.back().train_seconds();
    }
    // Recognition of one motion per clip: per clip, the fraction of recognisers that give the clip's
    // content label; per recogniser, its accuracy (for the range printed in the notes).
    struct Recognition {
        std::vector<double> per_clip, per_recogniser;
    };
    const auto recognise = [&](const std::vector<const Motion*>& m) {
        std::vector<Features> feats;
        feats.reserve(m.size());
        for (const Motion* x : m) feats.push_back(motion_to_features(*x));
        std::vector<const Features*> ptr;
        for (const auto& f : feats) ptr.push_back(&f);
        Recognition out;
        out.per_clip.assign(m.size(), 0.0);
        for (const auto& rec : recognisers) {
            const auto pred = rec.classify(ptr);
            int hits = 0;
            for (size_t i = 0; i < pred.size(); ++i) {
                const bool hit = pred[i] == rec.label_index(contents[i]);
                out.per_clip[i] += hit ? 1.0 / recognisers.size() : 0.0;
                hits += hit;
            }
            out.per_recogniser.push_back(static_cast<double>(hits) / pred.size());
        }
        return out;
    };
    const auto accuracy = [&](const std::vector<Motion>& m) { return mean_of(recognise(pointers_of(m)).per_clip); };
    // Sample k of every clip's text, for each k, and their average: one sample per text leaves a
    // sampling error of about +-0.02 on 315 clips; N samples shrink it.
    const auto recognise_each_sample = [&](const std::vector<std::vector<Motion>>& per_clip) {
        std::vector<Recognition> by_sample;
        for (int k = 0; k < N; ++k) {
            std::vector<const Motion*> column;
            for (const auto& m : per_clip) column.push_back(&m[k]);
            by_sample.push_back(recognise(column));
        }
        return by_sample;
    };
    const auto average = [&](const std::vector<Recognition>& by_sample) {
        Recognition out;
        out.per_clip.assign(by_sample[0].per_clip.size(), 0.0);
        out.per_recogniser.assign(recognisers.size(), 0.0);
        for (const auto& r : by_sample) {
            for (size_t i = 0; i < out.per_clip.size(); ++i) out.per_clip[i] += r.per_clip[i] / N;
            for (size_t k = 0; k < out.per_recogniser.size(); ++k) out.per_recogniser[k] += r.per_recogniser[k] / N;
        }
        return out;
    };
    const auto range_of = [](const std::vector<double>& v) {
        const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
        return std::make_pair(*lo, *hi);
    };

    EvalReport r;
    r.clips = static_cast<int>(clips.size());
    r.recogniser_train_seconds = recogniser_seconds;
    const auto add_row = [&](const std::string& name, const MotionMetrics& m, double skate, double acc, double div) {
        EvalRow row;
        row.name = name;
        row.ape = m.ape;
        row.ave = m.ave;
        row.foot_skating = skate;
        row.accuracy = acc;
        row.diversity = div;
        r.rows.push_back(row);
    };
    const std::vector<double> real_ok = recognise(pointers_of(gt)).per_clip;
    r.real_accuracy = mean_of(real_ok);
    r.real_foot_skating = skating(gt);
    add_row("real motions (ground truth)", compute_metrics(pairs_of(gt)), r.real_foot_skating, r.real_accuracy, -1);

    const std::vector<const Motion*> gt_ptr = pointers_of(gt);
    std::vector<std::vector<const Motion*>> sample_ptr, held_ptr;
    std::vector<double> div, div_real, div_real_style;
    for (size_t i = 0; i < gt.size(); ++i) {
        sample_ptr.push_back(pointers_of(samples[i]));
        held_ptr.push_back(pointers_of(held_samples[i]));
        if (N >= 2) {
            div.push_back(sample_diversity(sample_ptr.back()));
            div_real.push_back(sample_diversity(pointers_of(retr_n[i])));
            div_real_style.push_back(sample_diversity(pointers_of(retr_style_n[i])));
        }
    }
    const MultiSampleMetrics multi = compute_multi_sample_metrics(gt_ptr, sample_ptr);
    const MultiSampleMetrics multi_held = compute_multi_sample_metrics(gt_ptr, held_ptr);
    std::vector<Motion> best, worst;
    for (size_t i = 0; i < gt.size(); ++i) {
        best.push_back(samples[i][multi.best_index[i]]);
        worst.push_back(samples[i][multi.worst_index[i]]);
    }
    // The checks and the per-content table use every sample; the one-sample rows (sample 0) are the
    // paper's.
    const std::vector<Recognition> gen_by_sample = recognise_each_sample(samples);
    const std::vector<Recognition> held_by_sample = recognise_each_sample(held_samples);
    const Recognition gen_all = average(gen_by_sample), held_all = average(held_by_sample);
    r.per_content = per_content_accuracy(contents, real_ok, gen_all.per_clip, held_all.per_clip);
    const double gen_acc = mean_of(gen_all.per_clip), held_acc = mean_of(held_all.per_clip);
    const double gen1_acc = mean_of(gen_by_sample[0].per_clip), held1_acc = mean_of(held_by_sample[0].per_clip);
    const auto gen_spread = range_of(gen_all.per_recogniser), held_spread = range_of(held_all.per_recogniser);
    const std::string n = std::to_string(N);
    add_row("TEMOS, test sentences, 1 sample", compute_metrics(pairs_of(gen1)), skating(gen1), gen1_acc,
            N >= 2 ? mean_of(div) : -1);
    if (N >= 2) {
        add_row("TEMOS, test sentences, average of " + n, multi.average, skating_all(samples), gen_acc, -1);
        add_row("TEMOS, test sentences, best of " + n + " (root APE)", multi.best, skating(best), accuracy(best), -1);
        add_row("TEMOS, test sentences, worst of " + n + " (root APE)", multi.worst, skating(worst), accuracy(worst), -1);
    }
    add_row("TEMOS, test sentences, latent mean (z = mu)", compute_metrics(pairs_of(latent_mean)), skating(latent_mean),
            accuracy(latent_mean), -1);
    add_row("TEMOS, held-out phrasings, 1 sample", compute_metrics(pairs_of(held)), skating(held), held1_acc, -1);
    if (N >= 2)
        add_row("TEMOS, held-out phrasings, average of " + n, multi_held.average, skating_all(held_samples), held_acc, -1);
    add_row("TEMOS motion path: real encoded, mean decoded", compute_metrics(pairs_of(motion_path)),
            skating(motion_path), accuracy(motion_path), -1);
    const size_t static_row = r.rows.size();
    add_row("baseline: static mean pose", compute_metrics(pairs_of(stat)), skating(stat), accuracy(stat), 0.0);
    add_row("baseline: random same-label train motion", compute_metrics(pairs_of(retr)), skating(retr), accuracy(retr),
            N >= 2 ? mean_of(div_real) : -1);
    add_row("baseline: random same-label+style train motion", compute_metrics(pairs_of(retr_style)),
            skating(retr_style), accuracy(retr_style), N >= 2 ? mean_of(div_real_style) : -1);

    const auto singles = [](const std::vector<Motion>& m) {
        std::vector<std::vector<const Motion*>> out;
        for (const auto& x : m) out.push_back({&x});
        return out;
    };
    const std::vector<BodyRow> real_body = clip_body_rows(singles(gt)), test_body = clip_body_rows(sample_ptr),
                               held_body = clip_body_rows(held_ptr), path_body = clip_body_rows(singles(motion_path));
    r.body = {mean_body_row("real motions (ground truth)", real_body),
              mean_body_row("TEMOS, test sentences, all " + n + " samples", test_body),
              mean_body_row("TEMOS, held-out phrasings, all " + n + " samples", held_body),
              mean_body_row("TEMOS motion path: real encoded, mean decoded", path_body),
              mean_body_row("baseline: static mean pose", clip_body_rows(singles(stat)))};
    r.body_per_content = body_per_content(contents, real_body, test_body, held_body, path_body);
    add_root_ape_per_content(contents, gt, sample_ptr, retr, r.body_per_content);
    if (N >= 2) r.diversity_ratio = mean_of(div) / std::max(mean_of(div_real), 1e-9);

    std::ostringstream header;
    header << "temos-viz eval: " << split_name(o.split) << " split, " << clips.size() << " clips (" << frames
           << " frames at 12.5 fps), " << N << " samples per text, seed " << o.seed
           << (o.fact != 1.0 ? ", sigma scaled by " + fmt(o.fact, 2) : "") << "\nmodel: " << model->summary();
    std::ostringstream checks;
    const EvalRow& g = r.rows[1];
    const EvalRow& st = r.rows[static_row];
    char line[1024];
    std::snprintf(line, sizeof line,
                  "checks: APE root %.3f vs static mean %.3f (%s); APE mean local %.3f vs %.3f (%s); action accuracy "
                  "generated (all %d samples per text)/real: test sentences %.3f/%.3f = %.2f, held-out phrasings "
                  "%.3f/%.3f = %.2f (>= 0.80: %s, %s)\n",
                  g.ape.root, st.ape.root, g.ape.root < st.ape.root ? "better" : "NOT better", g.ape.mean_local,
                  st.ape.mean_local, g.ape.mean_local < st.ape.mean_local ? "better" : "NOT better", N, gen_acc,
                  r.real_accuracy, gen_acc / std::max(r.real_accuracy, 1e-9), held_acc, r.real_accuracy,
                  held_acc / std::max(r.real_accuracy, 1e-9), gen_acc >= 0.8 * r.real_accuracy ? "yes" : "NO",
                  held_acc >= 0.8 * r.real_accuracy ? "yes" : "NO");
    checks << line;
    if (N >= 2) {
        // Sample k of every text comes from one and the same noise (seeded as the release seeds
        // it), so the one-sample row is one draw for the whole split, not an average over texts.
        std::vector<double> root_ape_by_sample_index;
        for (const MotionMetrics& m : multi.by_index) root_ape_by_sample_index.push_back(m.ape.root);
        std::snprintf(line, sizeof line,
                      "one sample by sample index (index k of every text draws the same noise): root APE %.3f for "
                      "index 0 (the 1-sample row), %.3f..%.3f over the %d indices; the diversity rests on the same "
                      "%d draws, so compare models' diversity at 10 samples or more\n",
                      root_ape_by_sample_index[0],
                      *std::min_element(root_ape_by_sample_index.begin(), root_ape_by_sample_index.end()),
                      *std::max_element(root_ape_by_sample_index.begin(), root_ape_by_sample_index.end()), N, N);
        checks << line;
    }
    std::snprintf(line, sizeof line,
                  "notes: metres (MMM units / 1000), compared at 12.5 fps over the ground-truth length; diversity = mean "
                  "pairwise distance of the %d samples of a text (baseline rows: %d random same-label motions, of the "
                  "test clip's style too, %d clips without a train clip of their style drawn same-label); action "
                  "accuracy = mean of %d 1-D conv recognisers (seeds %d..%d) trained on real train motions (%.0f s), "
                  "their range: test sentences %.3f..%.3f, held-out %.3f..%.3f; %.0f s in total\n",
                  N, N, unstyled, o.recognisers, static_cast<int>(kFirstRecogniserSeed),
                  static_cast<int>(kFirstRecogniserSeed) + o.recognisers - 1, recogniser_seconds, gen_spread.first,
                  gen_spread.second, held_spread.first, held_spread.second,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    checks << line;
    checks << body_aims(r);
    r.table = render_table(r, header.str(), false) + checks.str() + render_per_content(r.per_content, false) +
              render_body(r, false);
    if (!o.markdown.empty())
        write_file_atomically(o.markdown, render_table(r, header.str(), true) + "\n" + checks.str() + "\n" +
                                              render_per_content(r.per_content, true) + "\n" + render_body(r, true));
    return r;
}

}  // namespace tv
