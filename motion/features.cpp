// features.cpp: the TEMOS release's rifke features (features.h), in double, stored as float32.
#include "motion/features.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tv {
namespace {

// The float32 values of kit-mmm-xyz-jfeats_{mean,std}.pt, printed with 9 significant digits so
// that they convert back to the exact same floats (checked bit for bit by the features test).
const FeatureStats kOfficialStats = {
    // mean
    {
     542.997681f, 0.0188686159f, 619.062683f, 8.1683979f, -6.9780879f, 725.592896f,
     -6.47698498f, -8.95265007f, 764.670166f, 1.51155603f, -11.1316738f, 786.716431f,
     17.1149902f, -109.847855f, 755.992249f, -0.562776923f, -139.711655f, 630.715454f,
     -74.4638901f, -125.089714f, 531.954468f, -69.220787f, 91.942543f, 773.34845f,
     3.58588862f, 139.96434f, 653.6651f, -68.5062943f, 136.284576f, 555.538574f,
     -67.5928421f, -49.924778f, 542.782776f, 0.0452402234f, -95.1815491f, 322.749542f,
     33.4474831f, -115.431335f, 107.72364f, -38.323185f, -118.655075f, 87.9429016f,
     -20.7744827f, -133.213379f, 67.3445969f, 21.8648663f, 49.924778f, 543.212585f,
     -0.0452403314f, 80.0847931f, 320.73761f, 27.4898815f, 93.0992889f, 102.374306f,
     -35.2412071f, 97.5060196f, 83.2546844f, -17.5313072f, 114.301262f, 64.0979614f,
     24.8586197f, 0.0037830323f, 0.214450315f, 19.5416317f,
    },
    // std
    {
     102.274773f, 9.44338894f, 105.865013f, 16.1061344f, 32.7398949f, 114.068436f,
     49.3272934f, 40.4833755f, 118.605042f, 56.9121208f, 45.5869827f, 121.176437f,
     60.5245438f, 40.8232613f, 121.491852f, 63.0933723f, 69.3266373f, 130.545776f,
     93.2962418f, 108.875893f, 149.114502f, 131.67688f, 44.645546f, 123.653748f,
     62.2908249f, 67.0839233f, 134.737595f, 94.8274918f, 103.858475f, 151.421432f,
     133.449814f, 5.10787678f, 103.110718f, 12.4313269f, 44.3510551f, 101.62722f,
     63.0578423f, 73.7921753f, 111.286484f, 98.4372253f, 77.7610245f, 112.225006f,
     104.467163f, 83.6864319f, 112.620766f, 115.191429f, 5.10787678f, 101.735542f,
     12.4313269f, 44.5314522f, 100.380913f, 63.0124207f, 70.6874466f, 112.135643f,
     97.8176956f, 75.0972595f, 113.154701f, 104.01635f, 81.7882462f, 113.663002f,
     114.804039f, 0.600295126f, 20.6023293f, 35.897419f,
    },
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
            double* o = f + local_feature_dim(j);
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
            const double* p = f + local_feature_dim(j);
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
