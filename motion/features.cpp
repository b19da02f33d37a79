// features.cpp: the rifke features of temos.md sec. 2, computed in double, stored as float32.
#include "motion/features.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tv {
namespace {

constexpr int kLocal = kNumJoints - 1;  // 20 joints without the root

const FeatureStats kOfficialStats = {
    {542.998f,   0.0188686f, 619.063f,  8.1684f,   -6.97809f, 725.593f,  -6.47698f, -8.95265f,
     764.67f,    1.51156f,   -11.1317f, 786.716f,  17.115f,   -109.848f, 755.992f,  -0.562777f,
     -139.712f,  630.715f,   -74.4639f, -125.09f,  531.954f,  -69.2208f, 91.9425f,  773.348f,
     3.58589f,   139.964f,   653.665f,  -68.5063f, 136.285f,  555.539f,  -67.5928f, -49.9248f,
     542.783f,   0.0452402f, -95.1815f, 322.75f,   33.4475f,  -115.431f, 107.724f,  -38.3232f,
     -118.655f,  87.9429f,   -20.7745f, -133.213f, 67.3446f,  21.8649f,  49.9248f,  543.213f,
     -0.0452403f, 80.0848f,  320.738f,  27.4899f,  93.0993f,  102.374f,  -35.2412f, 97.506f,
     83.2547f,   -17.5313f,  114.301f,  64.098f,   24.8586f,  0.00378303f, 0.21445f, 19.5416f},
    {102.275f,  9.44339f,  105.865f, 16.1061f,  32.7399f,  114.068f, 49.3273f,  40.4834f,
     118.605f,  56.9121f,  45.587f,  121.176f,  60.5245f,  40.8233f, 121.492f,  63.0934f,
     69.3266f,  130.546f,  93.2962f, 108.876f,  149.115f,  131.677f, 44.6455f,  123.654f,
     62.2908f,  67.0839f,  134.738f, 94.8275f,  103.858f,  151.421f, 133.45f,   5.10788f,
     103.111f,  12.4313f,  44.3511f, 101.627f,  63.0578f,  73.7922f, 111.286f,  98.4372f,
     77.761f,   112.225f,  104.467f, 83.6864f,  112.621f,  115.191f, 5.10788f,  101.736f,
     12.4313f,  44.5315f,  100.381f, 63.0124f,  70.6874f,  112.136f, 97.8177f,  75.0973f,
     113.155f,  104.016f,  81.7882f, 113.663f,  114.804f,  0.600295f, 20.6023f, 35.8974f},
};

// The two joint pairs whose differences define the across-vector (right minus left).
struct HeadingJoints {
    int right_a, left_a, right_b, left_b;
};

HeadingJoints heading_joints(HeadingMode mode) {
    if (mode == HeadingMode::kOfficialKneesElbows) {
        // The release drops the root, then indexes the 20-joint array with the 21-joint indices
        // RH=16, LH=11, RS=8, LS=5, which land on 17=RK, 12=LK, 9=RE, 6=LE.
        return {kRK, kLK, kRE, kLE};
    }
    return {kRH, kLH, kRS, kLS};
}

double heading_of(const Motion& m, int t, const HeadingJoints& h) {
    const glm::dvec3 across = (glm::dvec3(m.at(t, h.right_a)) - glm::dvec3(m.at(t, h.left_a))) +
                              (glm::dvec3(m.at(t, h.right_b)) - glm::dvec3(m.at(t, h.left_b)));
    // forward = (-across_z, across_x), theta = atan2(forward[0], forward[1]).
    return std::atan2(-across.z, across.x);
}

}  // namespace

Features make_features(int frames) {
    if (frames < 0) throw std::invalid_argument("make_features: negative frame count");
    Features f;
    f.frames = frames;
    f.values.assign(static_cast<size_t>(frames) * kNumFeatures, 0.0f);
    return f;
}

const FeatureStats& official_kit_stats() { return kOfficialStats; }

FeatureStats compute_feature_stats(const std::vector<Features>& sequences) {
    std::array<double, kNumFeatures> sum{}, sum_sq{};
    long long n = 0;
    // Two passes (mean, then squared deviations) so large offsets like the ~540 root height do
    // not lose precision.
    for (const Features& f : sequences) {
        for (int t = 0; t < f.frames; ++t)
            for (int d = 0; d < kNumFeatures; ++d) sum[d] += f.at(t, d);
        n += f.frames;
    }
    if (n < 2) throw std::invalid_argument("compute_feature_stats: need at least two frames");
    std::array<double, kNumFeatures> mean{};
    for (int d = 0; d < kNumFeatures; ++d) mean[d] = sum[d] / static_cast<double>(n);
    for (const Features& f : sequences)
        for (int t = 0; t < f.frames; ++t)
            for (int d = 0; d < kNumFeatures; ++d) {
                const double e = f.at(t, d) - mean[d];
                sum_sq[d] += e * e;
            }
    FeatureStats stats;
    for (int d = 0; d < kNumFeatures; ++d) {
        stats.mean[d] = static_cast<float>(mean[d]);
        stats.std[d] = static_cast<float>(std::sqrt(sum_sq[d] / static_cast<double>(n - 1)));
    }
    return stats;
}

double soft_min_floor(const Motion& motion) {
    const int T = motion.frames();
    if (T == 0) return 0.0;
    double lo = INFINITY, hi = -INFINITY;
    for (int t = 0; t < T; ++t) {
        double h = INFINITY;
        for (int j : kFootJoints) h = std::min(h, static_cast<double>(motion.at(t, j).y));
        lo = std::min(lo, h);
        hi = std::max(hi, h);
    }
    return lo - std::log(0.5 + std::exp(lo - hi));
}

double heading_angle(const Motion& motion, int frame, HeadingMode mode) {
    if (frame < 0 || frame >= motion.frames()) throw std::out_of_range("heading_angle: frame out of range");
    return heading_of(motion, frame, heading_joints(mode));
}

std::vector<double> motion_to_features_f64(const Motion& motion, HeadingMode mode) {
    const int T = motion.frames();
    std::vector<double> out(static_cast<size_t>(T) * kNumFeatures, 0.0);
    if (T == 0) return out;
    const double floor = soft_min_floor(motion);
    const HeadingJoints hj = heading_joints(mode);
    double prev_theta = 0.0, prev_x = 0.0, prev_z = 0.0;
    for (int t = 0; t < T; ++t) {
        double* f = &out[static_cast<size_t>(t) * kNumFeatures];
        const glm::dvec3 root(motion.at(t, kRoot));
        const double theta = heading_of(motion, t, hj);
        const double c = std::cos(theta), s = std::sin(theta);
        f[kFeatRootHeight] = root.y - floor;
        for (int j = 1; j < kNumJoints; ++j) {
            const glm::dvec3 p(motion.at(t, j));
            const double x = p.x - root.x, z = p.z - root.z;
            double* o = f + kFeatLocalJoints + 3 * (j - 1);
            o[0] = x * c - z * s;
            o[1] = p.y - floor;
            o[2] = x * s + z * c;
        }
        const double vx = t == 0 ? 0.0 : root.x - prev_x;
        const double vz = t == 0 ? 0.0 : root.z - prev_z;
        f[kFeatDTheta] = t == 0 ? 0.0 : theta - prev_theta;  // not wrapped, as the release
        f[kFeatVelX] = vx * c - vz * s;
        f[kFeatVelZ] = vx * s + vz * c;
        prev_theta = theta;
        prev_x = root.x;
        prev_z = root.z;
    }
    return out;
}

std::vector<glm::dvec3> features_to_joints_f64(const double* values, int frames) {
    std::vector<glm::dvec3> out(static_cast<size_t>(frames) * kNumJoints);
    // theta = cumsum(dtheta) - dtheta_0 and traj = cumsum(v) - v_0: frame 0 contributes nothing,
    // so the output starts at the origin with heading 0 whatever the network predicted there.
    double theta = 0.0, tx = 0.0, tz = 0.0;
    for (int t = 0; t < frames; ++t) {
        const double* f = values + static_cast<size_t>(t) * kNumFeatures;
        if (t > 0) theta += f[kFeatDTheta];
        const double c = std::cos(theta), s = std::sin(theta);
        if (t > 0) {
            const double vx = f[kFeatVelX], vz = f[kFeatVelZ];
            tx += vx * c + vz * s;
            tz += -vx * s + vz * c;
        }
        glm::dvec3* o = &out[static_cast<size_t>(t) * kNumJoints];
        o[kRoot] = glm::dvec3(tx, f[kFeatRootHeight], tz);
        for (int j = 1; j < kNumJoints; ++j) {
            const double* p = f + kFeatLocalJoints + 3 * (j - 1);
            o[j] = glm::dvec3(p[0] * c + p[2] * s + tx, p[1], -p[0] * s + p[2] * c + tz);
        }
    }
    return out;
}

Features motion_to_features(const Motion& motion, HeadingMode mode) {
    const std::vector<double> v = motion_to_features_f64(motion, mode);
    Features f = make_features(motion.frames());
    std::transform(v.begin(), v.end(), f.values.begin(), [](double x) { return static_cast<float>(x); });
    return f;
}

Motion features_to_motion(const Features& features, float fps) {
    if (features.values.size() != static_cast<size_t>(features.frames) * kNumFeatures)
        throw std::invalid_argument("features_to_motion: values size does not match frames x 64");
    const std::vector<double> v(features.values.begin(), features.values.end());
    const std::vector<glm::dvec3> joints = features_to_joints_f64(v.data(), features.frames);
    Motion m = make_motion(features.frames, fps);
    for (size_t i = 0; i < joints.size(); ++i) m.joints[i] = glm::vec3(joints[i]);
    return m;
}

void normalise_features(Features& features, const FeatureStats& stats) {
    for (int t = 0; t < features.frames; ++t)
        for (int d = 0; d < kNumFeatures; ++d)
            features.at(t, d) = (features.at(t, d) - stats.mean[d]) / (stats.std[d] + 1e-12f);
}

void unnormalise_features(Features& features, const FeatureStats& stats) {
    for (int t = 0; t < features.frames; ++t)
        for (int d = 0; d < kNumFeatures; ++d) features.at(t, d) = features.at(t, d) * stats.std[d] + stats.mean[d];
}

Motion canonicalise_motion(const Motion& motion, HeadingMode mode) {
    const std::vector<double> v = motion_to_features_f64(motion, mode);
    const std::vector<glm::dvec3> joints = features_to_joints_f64(v.data(), motion.frames());
    Motion m = motion;
    for (size_t i = 0; i < joints.size(); ++i) m.joints[i] = glm::vec3(joints[i]);
    return m;
}

Motion mirror_motion(const Motion& motion) {
    Motion m = motion;
    for (int t = 0; t < motion.frames(); ++t)
        for (int j = 0; j < kNumJoints; ++j) {
            const glm::vec3 p = motion.at(t, joint_mirror(j));
            m.at(t, j) = glm::vec3(-p.x, p.y, p.z);
        }
    return m;
}

}  // namespace tv
