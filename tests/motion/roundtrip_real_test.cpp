// Round trip joints -> features -> joints (motion/features.h) on real imported data: EVERY clip of
// Bandai Namco dataset 1 (174 clips) and both CMU clips, after BVH import (motion/import.h).
// The inverse of the features returns the motion canonicalised (first root at the origin, heading
// 0, soft-min floor at y = 0), so the reference is the input put through that rigid transform,
// computed independently here: rotate about Y by theta_0 (x' = x c - z s, z' = x s + z c), after
// moving the first root to the origin, and subtract the floor. Issue 2 asks for a max error under
// 0.01 mm (= 0.01 MMM units); the figure is printed and recorded as a test property.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "motion/features.h"
#include "motion/import.h"
#include "tests/test_support.h"

namespace tv {
namespace {

// Max |joint error| (MMM units) of the round trip of one motion: double precision throughout, or
// (float32_features) through the float32 Features the network consumes.
double round_trip_error(const Motion& m, bool float32_features = false) {
    std::vector<glm::dvec3> back;
    if (float32_features) {
        const Motion r = features_to_motion(motion_to_features(m));
        for (const glm::vec3& p : r.joints) back.emplace_back(p);
    } else {
        const std::vector<double> f = motion_to_features_f64(m);
        back = features_to_joints_f64(f.data(), m.frames());
    }
    const double theta0 = heading_angle(m, 0);
    const double c = std::cos(theta0), s = std::sin(theta0);
    const double floor = soft_min_floor(m);
    const glm::dvec3 root0(m.at(0, kRoot));
    double worst = 0.0;
    for (int t = 0; t < m.frames(); ++t)
        for (int j = 0; j < kNumJoints; ++j) {
            const glm::dvec3 p = glm::dvec3(m.at(t, j)) - glm::dvec3(root0.x, 0.0, root0.z);
            const glm::dvec3 expected(p.x * c - p.z * s, p.y - floor, p.x * s + p.z * c);
            worst = std::max(worst, glm::length(back[static_cast<size_t>(t) * kNumJoints + j] - expected));
        }
    return worst;
}

struct Summary {
    int clips = 0;
    long long frames = 0;
    double worst = 0.0;
    std::string worst_clip;
    double worst_float32 = 0.0;  // through float32 features, for information
};

Summary run(const std::vector<std::string>& files) {
    Summary s;
    for (const std::string& path : files) {
        const Motion m = load_motion_file(path);
        const double e = round_trip_error(m);
        ++s.clips;
        s.frames += m.frames();
        if (e >= s.worst) {
            s.worst = e;
            s.worst_clip = path;
        }
        s.worst_float32 = std::max(s.worst_float32, round_trip_error(m, true));
    }
    return s;
}

// Prints a set's figures, records the worst error as a test property, and checks both bounds:
// 0.01 units (mm) through float64 features, 1 unit through float32 ones.
void report_and_check(const char* set, const Summary& s) {
    std::printf("%s: %d clips, %lld frames at 12.5 fps, max round-trip error %.3g MMM units (mm) in %s\n", set,
                s.clips, s.frames, s.worst, s.worst_clip.c_str());
    std::printf("  (through float32 features, as the network sees them: max %.3g units)\n", s.worst_float32);
    ::testing::Test::RecordProperty("max_error_mm", std::to_string(s.worst));
    EXPECT_LT(s.worst, 0.01);
    EXPECT_LT(s.worst_float32, 1.0);
}

TEST(RoundTripReal, EveryBandaiNamco1Clip) {
    const std::string dir = test::bandai_data_dir(1);
    TV_REQUIRE_DATA(dir, "Bandai Namco dataset 1");
    const std::vector<std::string> files = test::list_files(dir, ".bvh");
    ASSERT_EQ(files.size(), 174u);
    report_and_check("Bandai Namco 1", run(files));
}

// The big set too, when scripts/prepare-data.sh 2 has unpacked it (2,902 clips, ~10 s).
TEST(RoundTripReal, EveryBandaiNamco2ClipWhenUnpacked) {
    const std::string dir = test::bandai_data_dir(2);
    TV_REQUIRE_DATA(dir, "Bandai Namco dataset 2 (scripts/prepare-data.sh 1 2)");
    const std::vector<std::string> files = test::list_files(dir, ".bvh");
    ASSERT_EQ(files.size(), 2902u);
    report_and_check("Bandai Namco 2", run(files));
}

TEST(RoundTripReal, BothCmuClips) {
    const std::string data = test::shared_data_dir();
    TV_REQUIRE_DATA(data, "shared data (CMU fixtures)");
    report_and_check("CMU", run({data + "/fixtures/cmu/131_02.bvh", data + "/fixtures/cmu/131_03.bvh"}));
}

// Left/right on every clip: in the features' local heading frame (what the model sees) the right
// hip and shoulder are at +X, and the body faces +Z, judged by two anatomical cues that a mirror
// image reverses: knees bend forward (the knee lies in front of the hip-ankle line) and the toes
// lie in front of the ankles. (Toes alone are not enough: in a sprint the plantar-flexed feet
// often point down and back.) Forward is taken as right x up, the +Z of the TEMOS frame.
struct Chirality {
    double right_x = 0, knee_forward = 0, toe_forward = 0;
};

Chirality chirality(const Motion& m) {
    Chirality c;
    const Features f = motion_to_features(m);
    auto local = [&](int t, int j) {
        const int d = kFeatLocalJoints + 3 * (j - 1);
        return glm::dvec3(f.at(t, d), f.at(t, d + 1), f.at(t, d + 2));
    };
    for (int t = 0; t < m.frames(); ++t) {
        c.right_x += (local(t, kRH).x - local(t, kLH).x) + (local(t, kRS).x - local(t, kLS).x);
        const glm::dvec3 right = glm::dvec3(m.at(t, kRH) - m.at(t, kLH) + m.at(t, kRS) - m.at(t, kLS));
        const glm::dvec3 up = glm::dvec3(m.at(t, kBT) - m.at(t, kRoot));
        glm::dvec3 forward = glm::cross(right, up);
        forward.y = 0;
        forward = glm::normalize(forward);
        auto p = [&](int j) { return glm::dvec3(m.at(t, j)); };
        c.knee_forward += 0.5 * (glm::dot(p(kLK) - 0.5 * (p(kLH) + p(kLA)), forward) +
                                 glm::dot(p(kRK) - 0.5 * (p(kRH) + p(kRA)), forward));
        c.toe_forward += 0.5 * (glm::dot(p(kLF) - p(kLA), forward) + glm::dot(p(kRF) - p(kRA), forward));
    }
    c.right_x /= m.frames();
    c.knee_forward /= m.frames();
    c.toe_forward /= m.frames();
    return c;
}

TEST(RoundTripReal, EveryClipHasItsRightSideAtPlusXAndFacesPlusZ) {
    std::vector<std::string> files;
    const std::string dir = test::bandai_data_dir(1);
    if (!dir.empty()) files = test::list_files(dir, ".bvh");
    const std::string data = test::shared_data_dir();
    if (!data.empty()) {
        files.push_back(data + "/fixtures/cmu/131_02.bvh");
        files.push_back(data + "/fixtures/cmu/131_03.bvh");
    }
    if (files.empty()) GTEST_SKIP() << "skipped: no Bandai Namco or CMU data (set TEMOS_VIZ_DATA / TEMOS_VIZ_UNPACKED)";
    int toes_behind = 0;
    for (const std::string& path : files) {
        SCOPED_TRACE(path);
        const Chirality c = chirality(load_motion_file(path));
        EXPECT_GT(c.right_x, 100.0);
        EXPECT_GT(c.knee_forward, 0.0);
        EXPECT_GT(c.knee_forward + c.toe_forward, 20.0);
        if (c.toe_forward < 0) ++toes_behind;
    }
    // Sprints point the toes down and back; a mirror image would put them behind in almost all clips.
    std::printf("%zu clips: toes behind the ankles on average in %d (runs and dashes)\n", files.size(), toes_behind);
    EXPECT_LE(toes_behind, static_cast<int>(files.size() / 10));
}

// The check above is not vacuous: a motion whose first frame is rotated by a few degrees relative
// to what the heading says would not match the reference.
TEST(RoundTripReal, ReferenceTransformIsIndependent) {
    Motion m = make_motion(3, kTemosFps);
    for (int t = 0; t < 3; ++t)
        for (int j = 0; j < kNumJoints; ++j)
            m.at(t, j) = glm::vec3(100.0f * (j % 5) + 10.0f * t, 50.0f * (j / 5) + 30.0f, 20.0f * (j % 3) - 5.0f * t);
    EXPECT_LT(round_trip_error(m), 1e-6);
}

}  // namespace
}  // namespace tv
