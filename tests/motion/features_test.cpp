// Known-value and round-trip tests of the TEMOS release's rifke features (motion/features.h).
#include "motion/features.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "motion/file_io.h"
#include "motion/foot_contact.h"
#include "motion/import.h"
#include "synthetic_motion.h"
#include "tests/test_support.h"

namespace tv {
namespace {

using test::Pose;

constexpr double kPi = 3.14159265358979323846;

// The reference canonicalisation written out directly: subtract the soft-min floor, move the
// first frame's root to the ground-plane origin and rotate every frame by the first frame's
// heading with the forward formula (x' = x c - z s, z' = x s + z c).
Motion reference_canonical(const Motion& m, HeadingMode mode) {
    const double floor = soft_min_floor(m);
    const double th = heading_angle(m, 0, mode);
    const double c = std::cos(th), s = std::sin(th);
    const glm::dvec3 r0(m.at(0, kRoot));
    Motion out = m;
    for (int t = 0; t < m.frames(); ++t)
        for (int j = 0; j < kNumJoints; ++j) {
            const glm::dvec3 p(m.at(t, j));
            const double x = p.x - r0.x, z = p.z - r0.z;
            out.at(t, j) = glm::vec3(glm::dvec3(x * c - z * s, p.y - floor, x * s + z * c));
        }
    return out;
}

double max_error(const Motion& a, const Motion& b) {
    EXPECT_EQ(a.frames(), b.frames());
    double e = 0.0;
    for (size_t i = 0; i < a.joints.size(); ++i)
        e = std::max(e, static_cast<double>(glm::length(glm::dvec3(a.joints[i]) - glm::dvec3(b.joints[i]))));
    return e;
}

TEST(Features, StraightWalkHasConstantForwardVelocityAndNoTurn) {
    const float speed = 19.5f;
    const Motion m = test::straight_walk(40, speed, 300.0f, -700.0f);
    for (HeadingMode mode : {HeadingMode::kOfficialKneesElbows, HeadingMode::kHipsShoulders}) {
        const Features f = motion_to_features(m, mode);
        ASSERT_EQ(f.frames, 40);
        EXPECT_EQ(f.at(0, kFeatVelX), 0.0f);
        EXPECT_EQ(f.at(0, kFeatVelZ), 0.0f);
        for (int t = 0; t < f.frames; ++t) {
            EXPECT_NEAR(f.at(t, kFeatDTheta), 0.0, 1e-6) << t;
            if (t > 0) {
                EXPECT_NEAR(f.at(t, kFeatVelX), 0.0, 1e-3) << t;
                EXPECT_NEAR(f.at(t, kFeatVelZ), speed, 1e-3) << t;
            }
            // Local coordinates do not see the translation: LS stays where the pose put it.
            const Pose pose = test::symmetric_mean_pose();
            EXPECT_NEAR(f.at(t, kFeatLocalJoints + 3 * (kLS - 1) + 0), pose[kLS].x, 1e-3);
            EXPECT_NEAR(f.at(t, kFeatLocalJoints + 3 * (kLS - 1) + 2), pose[kLS].z, 1e-3);
        }
    }
}

TEST(Features, RootHeightIsMeasuredAboveTheSoftMinFloor) {
    const Motion m = test::straight_walk(30, 10.0f);
    double lo = INFINITY, hi = -INFINITY;
    for (int t = 0; t < m.frames(); ++t) {
        double h = INFINITY;
        for (int j : kFootJoints) h = std::min(h, static_cast<double>(m.at(t, j).y));
        lo = std::min(lo, h);
        hi = std::max(hi, h);
    }
    const double floor = lo - std::log(0.5 + std::exp(lo - hi));
    EXPECT_NEAR(soft_min_floor(m), floor, 1e-9);
    const Features f = motion_to_features(m);
    for (int t = 0; t < m.frames(); ++t) {
        EXPECT_NEAR(f.at(t, kFeatRootHeight), m.at(t, kRoot).y - floor, 1e-3);
        EXPECT_NEAR(f.at(t, kFeatLocalJoints + 3 * (kRF - 1) + 1), m.at(t, kRF).y - floor, 1e-3);
    }
    // A constant foot height h gives floor = h - ln(1.5).
    const Motion still = test::build_motion(5, kTemosFps, [](int, Pose&, glm::vec2&, double&) {});
    double h = INFINITY;
    for (int j : kFootJoints) h = std::min(h, static_cast<double>(still.at(0, j).y));
    EXPECT_NEAR(soft_min_floor(still), h - std::log(1.5), 1e-6);
}

TEST(Features, TurnInPlaceGivesTheTurnRateAndNoVelocity) {
    const double rate = 0.07;
    const Motion m = test::turn_in_place(30, rate, 0.4);
    const Features f = motion_to_features(m);
    EXPECT_EQ(f.at(0, kFeatDTheta), 0.0f);
    for (int t = 1; t < f.frames; ++t) {
        EXPECT_NEAR(f.at(t, kFeatDTheta), rate, 1e-6) << t;
        EXPECT_NEAR(f.at(t, kFeatVelX), 0.0, 1e-3);
        EXPECT_NEAR(f.at(t, kFeatVelZ), 0.0, 1e-3);
    }
    // The heading itself is the yaw of the construction.
    for (int t = 0; t < m.frames(); ++t) EXPECT_NEAR(heading_angle(m, t), 0.4 + rate * t, 1e-6);
    // Local poses are invariant to the turn: every frame equals frame 0.
    for (int t = 1; t < f.frames; ++t)
        for (int d = kFeatLocalJoints; d < kFeatDTheta; ++d) EXPECT_NEAR(f.at(t, d), f.at(0, d), 1e-3);
}

TEST(Features, FastTurnKeepsUnwrappedTwoPiSpikes) {
    // 0.9 rad/frame crosses +-pi every few frames: the release does not wrap, so dtheta is either
    // the rate or the rate - 2 pi, and the inverse still integrates the right heading.
    const double rate = 0.9;
    const Motion m = test::turn_in_place(25, rate);
    const Features f = motion_to_features(m);
    int spikes = 0;
    for (int t = 1; t < f.frames; ++t) {
        const double d = f.at(t, kFeatDTheta);
        if (std::fabs(d - rate) < 1e-5) continue;
        EXPECT_NEAR(d, rate - 2 * kPi, 1e-5) << t;
        ++spikes;
    }
    EXPECT_GE(spikes, 3);
    EXPECT_LT(max_error(features_to_motion(f), reference_canonical(m, HeadingMode::kOfficialKneesElbows)), 1e-3);
}

TEST(Features, StandingStillHasZeroVelocityAndConstantPose) {
    const Motion m = test::build_motion(20, kTemosFps, [](int, Pose&, glm::vec2& root, double& yaw) {
        root = glm::vec2(-321.0f, 654.0f);
        yaw = 2.0;
    });
    const Features f = motion_to_features(m);
    for (int t = 0; t < f.frames; ++t) {
        EXPECT_EQ(f.at(t, kFeatDTheta), 0.0f);
        EXPECT_EQ(f.at(t, kFeatVelX), 0.0f);
        EXPECT_EQ(f.at(t, kFeatVelZ), 0.0f);
        for (int d = 0; d < kFeatDTheta; ++d) EXPECT_EQ(f.at(t, d), f.at(0, d));
    }
    // Heading 2 rad is removed: the local pose is the unrotated construction pose.
    const Pose pose = test::symmetric_mean_pose();
    for (int j = 1; j < kNumJoints; ++j) {
        EXPECT_NEAR(f.at(0, kFeatLocalJoints + 3 * (j - 1)), pose[j].x, 2e-3) << j;
        EXPECT_NEAR(f.at(0, kFeatLocalJoints + 3 * (j - 1) + 2), pose[j].z, 2e-3) << j;
    }
}

TEST(Features, OfficialHeadingUsesKneesAndElbows) {
    // Twist knees and elbows by 0.5 rad about the root: the official (quirk) heading follows the
    // twist, the corrected hips+shoulders heading does not.
    const Motion m = test::build_motion(3, kTemosFps, [](int, Pose& p, glm::vec2&, double&) {
        for (int j : {kLK, kRK, kLE, kRE}) p[j] = test::yaw_rotate(p[j], 0.5);
    });
    EXPECT_NEAR(heading_angle(m, 1, HeadingMode::kOfficialKneesElbows), 0.5, 1e-6);
    EXPECT_NEAR(heading_angle(m, 1, HeadingMode::kHipsShoulders), 0.0, 1e-6);
    // The across vector lands on +X: after the official rotation, RK - LK has no z component.
    const Features f = motion_to_features(m);
    const int rk = kFeatLocalJoints + 3 * (kRK - 1), lk = kFeatLocalJoints + 3 * (kLK - 1);
    EXPECT_NEAR(f.at(1, rk + 2) - f.at(1, lk + 2), 0.0, 1e-3);
    EXPECT_GT(f.at(1, rk) - f.at(1, lk), 0.0f);
}

TEST(Features, RoundTripIsTheFirstFrameCanonicalisation) {
    for (unsigned seed : {1u, 2u, 3u}) {
        const Motion m = test::wandering_motion(300, seed);
        for (HeadingMode mode : {HeadingMode::kOfficialKneesElbows, HeadingMode::kHipsShoulders}) {
            const Motion ref = reference_canonical(m, mode);
            // Through float32 features, as the network sees them.
            const double e_float = max_error(features_to_motion(motion_to_features(m, mode)), ref);
            // Through the double path the metrics use.
            const double e_double = max_error(canonicalise_motion(m, mode), ref);
            // The double path is exact; float32 features lose ~1e-6 rad of heading per 2 pi spike
            // (300 frames, several full turns, 3 m from the origin), still far below 0.01 mm.
            EXPECT_LT(e_double, 1e-3) << "seed " << seed;
            EXPECT_LT(e_float, 1e-2) << "seed " << seed;
            std::printf("round trip seed %u mode %d: max error float32 features %.3g, double %.3g units\n", seed,
                        static_cast<int>(mode), e_float, e_double);
        }
    }
}

TEST(Features, CanonicalisedMotionStartsAtOriginWithHeadingZero) {
    const Motion m = test::wandering_motion(50, 7);
    for (HeadingMode mode : {HeadingMode::kOfficialKneesElbows, HeadingMode::kHipsShoulders}) {
        const Motion c = canonicalise_motion(m, mode);
        EXPECT_NEAR(c.at(0, kRoot).x, 0.0, 1e-4);
        EXPECT_NEAR(c.at(0, kRoot).z, 0.0, 1e-4);
        EXPECT_NEAR(heading_angle(c, 0, mode), 0.0, 1e-5);
        EXPECT_NEAR(soft_min_floor(c), 0.0, 1e-3);
        EXPECT_EQ(c.fps, m.fps);
        // Canonicalising twice changes nothing.
        EXPECT_LT(max_error(canonicalise_motion(c, mode), c), 1e-3);
    }
}

TEST(Features, InverseIgnoresTheFirstFrameDThetaAndVelocity) {
    Features f = motion_to_features(test::wandering_motion(20, 4));
    const Motion a = features_to_motion(f);
    f.at(0, kFeatDTheta) = 1.7f;
    f.at(0, kFeatVelX) = 55.0f;
    f.at(0, kFeatVelZ) = -9.0f;
    EXPECT_LT(max_error(features_to_motion(f), a), 1e-6);
}

// The limb-weighted training loss (train --limb-weight) finds a joint's coordinates through
// local_feature_dim: changing those three dims moves that joint alone, by the change.
TEST(Features, LocalFeatureDimsOfAJointMoveThatJointOnly) {
    const Features f = motion_to_features(test::wandering_motion(12, 3));
    const Motion a = features_to_motion(f);
    for (int joint = 1; joint < kNumJoints; ++joint)
        for (int k = 0; k < 3; ++k) {
            Features g = f;
            g.at(5, local_feature_dim(joint) + k) += 10.0f;
            const Motion b = features_to_motion(g);
            for (int t = 0; t < a.frames(); ++t)
                for (int j = 0; j < kNumJoints; ++j) {
                    const double moved = glm::length(glm::dvec3(b.at(t, j)) - glm::dvec3(a.at(t, j)));
                    EXPECT_NEAR(moved, t == 5 && j == joint ? 10.0 : 0.0, 1e-3)
                        << "joint " << joint << " dim " << k << " frame " << t << " joint " << j;
                }
        }
}

TEST(Features, NormaliseRoundTrip) {
    std::mt19937 rng(11);
    std::normal_distribution<float> n(0.0f, 1.0f);
    const FeatureStats& st = official_kit_stats();
    Features f = make_features(50);
    for (int t = 0; t < f.frames; ++t)
        for (int d = 0; d < kNumFeatures; ++d) f.at(t, d) = st.mean[d] + st.std[d] * n(rng);
    const Features orig = f;
    normalise_features(f);
    double mean0 = 0.0;
    for (int t = 0; t < f.frames; ++t) mean0 += f.at(t, 0) / f.frames;
    EXPECT_LT(std::fabs(mean0), 0.5);  // standard-normal-ish after normalisation
    EXPECT_NEAR(f.at(3, 5), (orig.at(3, 5) - st.mean[5]) / (st.std[5] + 1e-12f), 1e-6);
    unnormalise_features(f);
    for (size_t i = 0; i < f.values.size(); ++i)
        EXPECT_NEAR(f.values[i], orig.values[i], 1e-4 * (1.0 + std::fabs(orig.values[i])));
}

TEST(Features, ComputedStatsOfASyntheticSet) {
    Features a = make_features(2), b = make_features(2);
    for (int d = 0; d < kNumFeatures; ++d) {
        a.at(0, d) = 1.0f;
        a.at(1, d) = 2.0f;
        b.at(0, d) = 3.0f;
        b.at(1, d) = 4.0f;
    }
    const FeatureStats s = compute_feature_stats({a, b});
    EXPECT_FLOAT_EQ(s.mean[10], 2.5f);
    EXPECT_NEAR(s.std[10], std::sqrt(5.0 / 3.0), 1e-6);  // unbiased
    EXPECT_THROW(compute_feature_stats({}), std::invalid_argument);
}

// The float32 payload of a torch .pt file (a stored zip whose local headers defer their sizes to
// data descriptors, so the central directory is read): the entry whose name ends in "/data/0".
std::vector<float> torch_pt_floats(const std::string& path) {
    const std::string z = read_file(path);
    auto u16 = [&](size_t at) { return static_cast<uint32_t>(static_cast<uint8_t>(z.at(at))) |
                                       static_cast<uint32_t>(static_cast<uint8_t>(z.at(at + 1))) << 8; };
    auto u32 = [&](size_t at) { return u16(at) | u16(at + 2) << 16; };
    size_t eocd = z.size() >= 22 ? z.size() - 22 : 0;
    while (eocd > 0 && u32(eocd) != 0x06054b50u) --eocd;
    if (u32(eocd) != 0x06054b50u) {
        ADD_FAILURE() << "no zip end record in " << path;
        return {};
    }
    const uint32_t entries = u16(eocd + 10);
    size_t cd = u32(eocd + 16);
    for (uint32_t e = 0; e < entries; ++e) {
        if (u32(cd) != 0x02014b50u) break;
        const uint32_t method = u16(cd + 10), csize = u32(cd + 20), name_len = u16(cd + 28), extra = u16(cd + 30),
                       comment = u16(cd + 32), local = u32(cd + 42);
        const std::string name = z.substr(cd + 46, name_len);
        if (name.size() >= 7 && name.compare(name.size() - 7, 7, "/data/0") == 0) {
            EXPECT_EQ(method, 0u) << "expected a stored (uncompressed) entry";
            const size_t data = local + 30 + u16(local + 26) + u16(local + 28);
            std::vector<float> out(csize / 4);
            std::memcpy(out.data(), z.data() + data, out.size() * 4);
            return out;
        }
        cd += 46 + name_len + extra + comment;
    }
    ADD_FAILURE() << "no data/0 entry in " << path;
    return {};
}

TEST(Features, OfficialStatsEqualTheReleaseFilesBitForBit) {
    const std::string dir = test::shared_data_dir();
    TV_REQUIRE_DATA(dir, "shared/data (kit-mmm-xyz-jfeats_*.pt)");
    const std::vector<float> mean = torch_pt_floats(dir + "/fixtures/temos/kit-mmm-xyz-jfeats_mean.pt");
    const std::vector<float> sd = torch_pt_floats(dir + "/fixtures/temos/kit-mmm-xyz-jfeats_std.pt");
    ASSERT_EQ(mean.size(), 64u);
    ASSERT_EQ(sd.size(), 64u);
    const FeatureStats& st = official_kit_stats();
    for (int d = 0; d < kNumFeatures; ++d) {
        EXPECT_EQ(std::memcmp(&mean[d], &st.mean[d], 4), 0) << "mean " << d << ": " << mean[d] << " vs " << st.mean[d];
        EXPECT_EQ(std::memcmp(&sd[d], &st.std[d], 4), 0) << "std " << d << ": " << sd[d] << " vs " << st.std[d];
    }
}

TEST(Features, OfficialStatsMatchThePrintedReference) {
    // The release's kit-mmm-xyz statistics to 6 significant digits: spot checks without the data.
    const FeatureStats& st = official_kit_stats();
    EXPECT_NEAR(st.mean[0], 542.998, 1e-3);
    EXPECT_NEAR(st.mean[63], 19.5416, 1e-4);
    EXPECT_NEAR(st.mean[61], 0.00378303, 1e-8);
    EXPECT_NEAR(st.std[0], 102.275, 1e-3);
    EXPECT_NEAR(st.std[61], 0.600295, 1e-6);
    EXPECT_NEAR(st.std[63], 35.8974, 1e-4);
}

TEST(Features, ImportedWalksLookLikeTheKitStatistics) {
    // Real Bandai Namco walks, imported into the TEMOS frame, must land where the official
    // statistics say KIT walks are: root ~543 above the floor, left side at -x', right at +x',
    // forward speed along +z', and within a few std of the mean once normalised. This catches a
    // sign, mirror or heading convention that disagrees with the release.
    const std::string dir = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(dir, "Bandai Namco dataset 1");
    const FeatureStats& st = official_kit_stats();
    int clips = 0;
    for (const std::string& path : test::list_files(dir, ".bvh")) {
        if (path.find("_walk_") == std::string::npos) continue;
        const Motion m = load_motion_file(path);
        const Features f = motion_to_features(m);
        double root = 0, ls = 0, rs = 0, lh = 0, rh = 0, vz = 0, vx = 0;
        for (int t = 0; t < f.frames; ++t) {
            root += f.at(t, kFeatRootHeight) / f.frames;
            ls += f.at(t, kFeatLocalJoints + 3 * (kLS - 1)) / f.frames;
            rs += f.at(t, kFeatLocalJoints + 3 * (kRS - 1)) / f.frames;
            lh += f.at(t, kFeatLocalJoints + 3 * (kLH - 1)) / f.frames;
            rh += f.at(t, kFeatLocalJoints + 3 * (kRH - 1)) / f.frames;
            vz += f.at(t, kFeatVelZ) / f.frames;
            vx += f.at(t, kFeatVelX) / f.frames;
        }
        SCOPED_TRACE(path);
        EXPECT_NEAR(root, st.mean[kFeatRootHeight], st.std[kFeatRootHeight]);
        EXPECT_LT(ls, -30.0);
        EXPECT_GT(rs, 30.0);
        EXPECT_LT(lh, -20.0);
        EXPECT_GT(rh, 20.0);
        EXPECT_GT(vz, 5.0);                 // walking forward, units per 12.5-fps frame
        EXPECT_LT(std::fabs(vx), 0.5 * vz);  // mostly not sideways
        // Normalised, the mean of every dimension is within 3 std of the KIT mean.
        Features n = f;
        normalise_features(n);
        for (int d = 0; d < kNumFeatures; ++d) {
            double mean = 0;
            for (int t = 0; t < n.frames; ++t) mean += n.at(t, d) / n.frames;
            EXPECT_LT(std::fabs(mean), 3.0) << "dim " << d;
        }
        ++clips;
    }
    EXPECT_GT(clips, 5);
    std::printf("checked %d imported walk clips against the KIT statistics\n", clips);
}

TEST(Features, MirrorSwapsSidesAndNegatesTurns) {
    const Motion m = test::wandering_motion(40, 9);
    const Motion mm = mirror_motion(m);
    EXPECT_LT(max_error(mirror_motion(mm), m), 1e-6);
    EXPECT_FLOAT_EQ(mm.at(5, kLS).x, -m.at(5, kRS).x);
    EXPECT_FLOAT_EQ(mm.at(5, kLS).y, m.at(5, kRS).y);
    for (HeadingMode mode : {HeadingMode::kOfficialKneesElbows, HeadingMode::kHipsShoulders}) {
        const Features a = motion_to_features(m, mode), b = motion_to_features(mm, mode);
        for (int t = 1; t < a.frames; ++t) {
            // Heading theta -> -theta, so dtheta flips sign (up to a 2 pi spike) and so do the
            // lateral velocity and every local x, with left and right exchanged.
            const double dd = std::remainder(static_cast<double>(a.at(t, kFeatDTheta)) + b.at(t, kFeatDTheta), 2 * kPi);
            EXPECT_NEAR(dd, 0.0, 1e-5) << t;
            EXPECT_NEAR(b.at(t, kFeatVelX), -a.at(t, kFeatVelX), 1e-3);
            EXPECT_NEAR(b.at(t, kFeatVelZ), a.at(t, kFeatVelZ), 1e-3);
            for (int j = 1; j < kNumJoints; ++j) {
                const int bj = kFeatLocalJoints + 3 * (j - 1), aj = kFeatLocalJoints + 3 * (joint_mirror(j) - 1);
                EXPECT_NEAR(b.at(t, bj), -a.at(t, aj), 1e-3);
                EXPECT_NEAR(b.at(t, bj + 1), a.at(t, aj + 1), 1e-3);
                EXPECT_NEAR(b.at(t, bj + 2), a.at(t, aj + 2), 1e-3);
            }
        }
    }
}

TEST(Features, EmptyAndOneFrameMotions) {
    EXPECT_EQ(motion_to_features(make_motion(0, kTemosFps)).frames, 0);
    EXPECT_EQ(features_to_motion(make_features(0)).frames(), 0);
    const Motion one = test::build_motion(1, kTemosFps, [](int, Pose&, glm::vec2& r, double& y) {
        r = glm::vec2(5.0f, 6.0f);
        y = 1.0;
    });
    EXPECT_LT(max_error(canonicalise_motion(one), reference_canonical(one, HeadingMode::kOfficialKneesElbows)), 1e-3);
    Features bad = make_features(3);
    bad.values.pop_back();
    EXPECT_THROW(features_to_motion(bad), std::invalid_argument);
}

}  // namespace
}  // namespace tv
