// metrics.cpp: APE / AVE as the TEMOS release computes them (protocol in metrics.h).
#include "motion/metrics.h"

#include <cmath>
#include <algorithm>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "motion/resample.h"

namespace tv {
namespace {

constexpr int kLocal = kNumJoints - 1;

// One motion after forward transform + explicit inverse, in metres.
struct Decomposed {
    int frames = 0;
    std::vector<glm::dvec3> root;    // (traj_x, root_y, traj_z)
    std::vector<glm::dvec2> traj;    // (traj_x, traj_z)
    std::vector<glm::dvec3> local;   // frames x 20, the local joints of the features
    std::vector<glm::dvec3> global;  // frames x 21, canonicalised
};

Motion truncated(const Motion& m, int frames) {
    Motion out = m;
    out.joints.resize(static_cast<size_t>(frames) * kNumJoints);
    return out;
}

Decomposed decompose(const Motion& m, HeadingMode mode) {
    Decomposed d;
    d.frames = m.frames();
    const std::vector<double> f = motion_to_features_f64(m, mode);
    const std::vector<glm::dvec3> joints = features_to_joints_f64(f.data(), d.frames);
    const double s = 1.0 / kMetricsUnitsPerMetre;
    d.root.resize(d.frames);
    d.traj.resize(d.frames);
    d.local.resize(static_cast<size_t>(d.frames) * kLocal);
    d.global.resize(joints.size());
    for (int t = 0; t < d.frames; ++t) {
        const glm::dvec3 r = joints[static_cast<size_t>(t) * kNumJoints] * s;
        d.root[t] = r;
        d.traj[t] = glm::dvec2(r.x, r.z);
        for (int j = 0; j < kLocal; ++j) {
            const double* p = &f[static_cast<size_t>(t) * kNumFeatures + local_feature_dim(j + 1)];
            d.local[static_cast<size_t>(t) * kLocal + j] = glm::dvec3(p[0], p[1], p[2]) * s;
        }
        for (int j = 0; j < kNumJoints; ++j)
            d.global[static_cast<size_t>(t) * kNumJoints + j] = joints[static_cast<size_t>(t) * kNumJoints + j] * s;
    }
    return d;
}

// Variance over time (T - 1 denominator) of a strided series of vectors.
template <typename V>
V variance(const std::vector<V>& v, int frames, int stride, int offset) {
    V mean(0.0);
    for (int t = 0; t < frames; ++t) mean += v[static_cast<size_t>(t) * stride + offset];
    mean /= static_cast<double>(frames);
    V acc(0.0);
    for (int t = 0; t < frames; ++t) {
        const V e = v[static_cast<size_t>(t) * stride + offset] - mean;
        acc += e * e;
    }
    return acc / static_cast<double>(frames - 1);
}

// Raw sums for one pair: APE numerators (summed over frames) and AVE values.
struct PairSums {
    int frames = 0;
    double ape_root = 0, ape_traj = 0, ave_root = 0, ave_traj = 0;
    std::array<double, kLocal> ape_local{}, ave_local{};
    std::array<double, kNumJoints> ape_global{}, ave_global{};
};

PairSums pair_sums(const Motion& gt_in, const Motion& gen_in, const MetricsOptions& options) {
    if (!(gt_in.fps > 0.0f) || !(gen_in.fps > 0.0f)) throw std::invalid_argument("metrics: motion fps must be positive");
    const Motion gen_rate =
        std::fabs(gen_in.fps - gt_in.fps) > 1e-4f * gt_in.fps ? resample_linear(gen_in, gt_in.fps) : gen_in;
    const int T = std::min(gt_in.frames(), gen_rate.frames());
    if (T < 2) throw std::invalid_argument("metrics: a pair needs a common length of at least 2 frames");
    const Decomposed a = decompose(truncated(gt_in, T), options.heading);
    const Decomposed b = decompose(truncated(gen_rate, T), options.heading);
    PairSums s;
    s.frames = T;
    for (int t = 0; t < T; ++t) {
        s.ape_root += glm::length(a.root[t] - b.root[t]);
        s.ape_traj += glm::length(a.traj[t] - b.traj[t]);
        for (int j = 0; j < kLocal; ++j) {
            const size_t i = static_cast<size_t>(t) * kLocal + j;
            s.ape_local[j] += glm::length(a.local[i] - b.local[i]);
        }
        for (int j = 0; j < kNumJoints; ++j) {
            const size_t i = static_cast<size_t>(t) * kNumJoints + j;
            s.ape_global[j] += glm::length(a.global[i] - b.global[i]);
        }
    }
    s.ave_root = glm::length(variance(a.root, T, 1, 0) - variance(b.root, T, 1, 0));
    s.ave_traj = glm::length(variance(a.traj, T, 1, 0) - variance(b.traj, T, 1, 0));
    for (int j = 0; j < kLocal; ++j)
        s.ave_local[j] = glm::length(variance(a.local, T, kLocal, j) - variance(b.local, T, kLocal, j));
    for (int j = 0; j < kNumJoints; ++j)
        s.ave_global[j] = glm::length(variance(a.global, T, kNumJoints, j) - variance(b.global, T, kNumJoints, j));
    return s;
}

MotionMetrics finish(const std::vector<PairSums>& pairs) {
    if (pairs.empty()) throw std::invalid_argument("metrics: no (ground truth, generated) pairs");
    MotionMetrics m;
    for (const PairSums& p : pairs) {
        m.frames += p.frames;
        m.ape.root += p.ape_root;
        m.ape.traj += p.ape_traj;
        m.ave.root += p.ave_root;
        m.ave.traj += p.ave_traj;
        for (int j = 0; j < kLocal; ++j) {
            m.ape_local[j] += p.ape_local[j];
            m.ave_local[j] += p.ave_local[j];
        }
        for (int j = 0; j < kNumJoints; ++j) {
            m.ape_global[j] += p.ape_global[j];
            m.ave_global[j] += p.ave_global[j];
        }
    }
    m.sequences = static_cast<int>(pairs.size());
    const double nf = static_cast<double>(m.frames), ns = static_cast<double>(m.sequences);
    m.ape.root /= nf;
    m.ape.traj /= nf;
    m.ave.root /= ns;
    m.ave.traj /= ns;
    for (int j = 0; j < kLocal; ++j) {
        m.ape_local[j] /= nf;
        m.ave_local[j] /= ns;
        m.ape.mean_local += m.ape_local[j] / kLocal;
        m.ave.mean_local += m.ave_local[j] / kLocal;
    }
    for (int j = 0; j < kNumJoints; ++j) {
        m.ape_global[j] /= nf;
        m.ave_global[j] /= ns;
        m.ape.mean_global += m.ape_global[j] / kNumJoints;
        m.ave.mean_global += m.ave_global[j] / kNumJoints;
    }
    return m;
}

}  // namespace

MotionMetrics compute_metrics(const std::vector<std::pair<const Motion*, const Motion*>>& pairs,
                              const MetricsOptions& options) {
    std::vector<PairSums> sums;
    sums.reserve(pairs.size());
    for (const auto& p : pairs) {
        if (!p.first || !p.second) throw std::invalid_argument("metrics: null motion in a pair");
        sums.push_back(pair_sums(*p.first, *p.second, options));
    }
    return finish(sums);
}

MotionMetrics compute_metrics(const Motion& ground_truth, const Motion& generated, const MetricsOptions& options) {
    return compute_metrics({{&ground_truth, &generated}}, options);
}

MultiSampleMetrics compute_multi_sample_metrics(const std::vector<const Motion*>& ground_truth,
                                                const std::vector<std::vector<const Motion*>>& samples,
                                                const MetricsOptions& options) {
    if (ground_truth.size() != samples.size())
        throw std::invalid_argument("metrics: one list of samples per ground-truth sequence is required");
    if (ground_truth.empty()) throw std::invalid_argument("metrics: no sequences");
    MultiSampleMetrics out;
    std::vector<PairSums> all, best, worst;
    std::vector<std::vector<PairSums>> by_index;
    for (size_t i = 0; i < ground_truth.size(); ++i) {
        if (samples[i].empty()) throw std::invalid_argument("metrics: a sequence has no samples");
        int bi = 0, wi = 0;
        double bv = INFINITY, wv = -INFINITY;
        std::vector<PairSums> mine;
        for (size_t k = 0; k < samples[i].size(); ++k) {
            if (!ground_truth[i] || !samples[i][k]) throw std::invalid_argument("metrics: null motion");
            mine.push_back(pair_sums(*ground_truth[i], *samples[i][k], options));
            if (by_index.size() <= k) by_index.emplace_back();
            by_index[k].push_back(mine.back());
            const double root_ape = mine.back().ape_root / mine.back().frames;
            if (root_ape < bv) { bv = root_ape; bi = static_cast<int>(k); }
            if (root_ape > wv) { wv = root_ape; wi = static_cast<int>(k); }
        }
        best.push_back(mine[bi]);
        worst.push_back(mine[wi]);
        all.insert(all.end(), mine.begin(), mine.end());
        out.best_index.push_back(bi);
        out.worst_index.push_back(wi);
    }
    out.average = finish(all);
    out.best = finish(best);
    out.worst = finish(worst);
    for (const auto& sums : by_index) out.by_index.push_back(finish(sums));
    return out;
}

double sample_diversity(const std::vector<const Motion*>& samples, const MetricsOptions& options) {
    if (samples.size() < 2) return 0.0;
    std::vector<Decomposed> d;
    const float fps = samples[0]->fps;
    for (const Motion* m : samples) {
        if (!m) throw std::invalid_argument("sample_diversity: null motion");
        const Motion same = std::fabs(m->fps - fps) > 1e-4f * fps ? resample_linear(*m, fps) : *m;
        d.push_back(decompose(same, options.heading));
    }
    double total = 0.0;
    int pairs = 0;
    for (size_t a = 0; a < d.size(); ++a)
        for (size_t b = a + 1; b < d.size(); ++b) {
            const int T = std::min(d[a].frames, d[b].frames);
            double sum = 0.0;
            for (size_t i = 0; i < static_cast<size_t>(T) * kNumJoints; ++i)
                sum += glm::length(d[a].global[i] - d[b].global[i]);
            total += T > 0 ? sum / (static_cast<double>(T) * kNumJoints) : 0.0;
            ++pairs;
        }
    return total / pairs;
}

}  // namespace tv
