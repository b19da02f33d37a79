// Known-value tests of APE/AVE (motion/metrics.h), multi-sample selection and diversity.
#include "motion/metrics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "motion/resample.h"
#include "synthetic_motion.h"
#include "tests/test_support.h"

namespace tv {
namespace {

void expect_all(const MetricColumns& c, double root, double traj, double local, double global, double tol,
                const char* what) {
    EXPECT_NEAR(c.root, root, tol) << what << " root";
    EXPECT_NEAR(c.traj, traj, tol) << what << " traj";
    EXPECT_NEAR(c.mean_local, local, tol) << what << " mean local";
    EXPECT_NEAR(c.mean_global, global, tol) << what << " mean global";
}

Motion offset(const Motion& m, glm::vec3 d, bool root, bool others) {
    Motion o = m;
    for (int t = 0; t < m.frames(); ++t)
        for (int j = 0; j < kNumJoints; ++j)
            if ((j == kRoot && root) || (j != kRoot && others)) o.at(t, j) += d;
    return o;
}

TEST(Metrics, IdenticalMotionsGiveZero) {
    const Motion m = test::wandering_motion(60, 3);
    const MotionMetrics r = compute_metrics(m, m);
    expect_all(r.ape, 0, 0, 0, 0, 1e-12, "APE");
    expect_all(r.ave, 0, 0, 0, 0, 1e-12, "AVE");
    EXPECT_EQ(r.frames, 60);
    EXPECT_EQ(r.sequences, 1);
}

TEST(Metrics, AConstantOffsetOfTheWholeBodyIsCanonicalisedAway) {
    // The protocol canonicalises both motions on their first frame and measures heights above
    // each motion's own floor, so moving the whole body by any constant vector changes nothing.
    const Motion m = test::wandering_motion(60, 5);
    const MotionMetrics r = compute_metrics(m, offset(m, glm::vec3(700.0f, 250.0f, -400.0f), true, true));
    expect_all(r.ape, 0, 0, 0, 0, 1e-6, "APE");
    expect_all(r.ave, 0, 0, 0, 0, 1e-6, "AVE");
}

TEST(Metrics, ARootHeightOffsetOfDMetresGivesRootApeD) {
    // Raising only the root by d: root_y differs by d in every frame (the floor comes from the
    // feet), the trajectory and the local joints do not move, one of the 21 global joints does.
    const double d = 0.08;
    const Motion m = test::wandering_motion(80, 6);
    const MotionMetrics r = compute_metrics(m, offset(m, glm::vec3(0.0f, 1000.0f * d, 0.0f), true, false));
    expect_all(r.ape, d, 0.0, 0.0, d / 21.0, 1e-6, "APE");
    EXPECT_NEAR(r.ape_global[kRoot], d, 1e-6);
    expect_all(r.ave, 0, 0, 0, 0, 1e-6, "AVE");  // a constant offset has no variance
}

TEST(Metrics, AHorizontalBodyOffsetOfDMetresGivesLocalApeD) {
    // Shifting every joint but the root sideways by d (the trajectory is the root's): each local
    // joint is d away in every frame, the root and trajectory are untouched, and 20 of the 21
    // global joints are d away.
    const double d = 0.05;
    const Motion m = test::straight_walk(50, 15.0f);
    const MotionMetrics r = compute_metrics(m, offset(m, glm::vec3(1000.0f * d, 0.0f, 0.0f), false, true));
    expect_all(r.ape, 0.0, 0.0, d, 20.0 * d / 21.0, 1e-6, "APE");
    for (int j = 0; j < kNumJoints - 1; ++j) EXPECT_NEAR(r.ape_local[j], d, 1e-6);
    // Straight walk: the heading is constant, so the offset is constant in every frame: AVE 0.
    expect_all(r.ave, 0, 0, 0, 0, 1e-6, "AVE");
}

TEST(Metrics, SpeedDifferenceGivesTheKnownTrajectoryErrors) {
    const int T = 40;
    const double v1 = 15.0, v2 = 11.0;  // units per frame along +Z
    const Motion a = test::straight_walk(T, static_cast<float>(v1)), b = test::straight_walk(T, static_cast<float>(v2));
    const MotionMetrics r = compute_metrics(a, b);
    // |v1 - v2| t summed over t = 0..T-1, / T frames, / 1000.
    const double ape = (v1 - v2) * (T - 1) / 2.0 / 1000.0;
    EXPECT_NEAR(r.ape.traj, ape, 1e-6);
    EXPECT_NEAR(r.ape.root, ape, 1e-6);
    EXPECT_NEAR(r.ape.mean_local, 0.0, 1e-6);
    EXPECT_NEAR(r.ape.mean_global, ape, 1e-6);  // every joint carried along
    // Var(v t), t = 0..T-1, with T - 1 in the denominator: v^2 T (T + 1) / 12 (in m^2).
    const double ave = (v1 * v1 - v2 * v2) * T * (T + 1) / 12.0 / 1e6;
    EXPECT_NEAR(r.ave.traj, ave, 1e-6 * ave);
    EXPECT_NEAR(r.ave.root, ave, 1e-6 * ave);
    EXPECT_NEAR(r.ave.mean_local, 0.0, 1e-9);
}

TEST(Metrics, PoolsFramesForApeAndSequencesForAve) {
    const Motion a = test::straight_walk(20, 15.0f), b = test::straight_walk(20, 11.0f);
    const Motion c = test::straight_walk(60, 15.0f), d = test::straight_walk(60, 15.0f);
    const MotionMetrics one = compute_metrics(a, b);
    const MotionMetrics both = compute_metrics({{&a, &b}, {&c, &d}});
    EXPECT_EQ(both.frames, 80);
    EXPECT_EQ(both.sequences, 2);
    EXPECT_NEAR(both.ape.traj, one.ape.traj * 20.0 / 80.0, 1e-9);
    EXPECT_NEAR(both.ave.traj, one.ave.traj / 2.0, 1e-9);
}

TEST(Metrics, ComparesOverTheCommonLengthAndTheGroundTruthRate) {
    // Longer generated motion: only the common prefix counts.
    const Motion gt = test::wandering_motion(40, 8);
    const Motion longer = test::wandering_motion(70, 8);
    expect_all(compute_metrics(gt, longer).ape, 0, 0, 0, 0, 1e-9, "prefix");
    // 12.5-fps generated motion vs 100 Hz ground truth: upsampled x8 before comparing. A motion
    // linear in time survives decimation + upsampling exactly.
    const Motion gt100 = test::build_motion(161, kKitFps, [](int t, test::Pose&, glm::vec2& root, double& yaw) {
        root = glm::vec2(2.0f * t, 3.0f * t);
        yaw = 0.3;
    });
    const Motion gen = decimate(gt100);
    const MotionMetrics r = compute_metrics(gt100, gen);
    EXPECT_EQ(r.frames, 161);
    expect_all(r.ape, 0, 0, 0, 0, 1e-6, "rates");
}

TEST(Metrics, AreSymmetricAndRotationInvariant) {
    const Motion a = test::wandering_motion(50, 21), b = test::wandering_motion(50, 22);
    const MotionMetrics ab = compute_metrics(a, b), ba = compute_metrics(b, a);
    EXPECT_GT(ab.ape.mean_global, 0.01);
    EXPECT_NEAR(ab.ape.root, ba.ape.root, 1e-12);
    EXPECT_NEAR(ab.ape.mean_local, ba.ape.mean_local, 1e-12);
    EXPECT_NEAR(ab.ave.mean_global, ba.ave.mean_global, 1e-12);
    // Rotating the generated motion about the vertical axis (any centre) changes nothing either:
    // canonicalisation removes the first frame's heading.
    Motion r = b;
    for (glm::vec3& p : r.joints) p = test::yaw_rotate(p - glm::vec3(300.0f, 0.0f, 0.0f), 2.2);
    const MotionMetrics ar = compute_metrics(a, r);
    EXPECT_NEAR(ar.ape.mean_global, ab.ape.mean_global, 1e-6);
    EXPECT_NEAR(ar.ave.traj, ab.ave.traj, 1e-6);
}

TEST(Metrics, RejectsDegeneratePairs) {
    const Motion one = test::straight_walk(1, 10.0f), m = test::straight_walk(10, 10.0f);
    EXPECT_THROW(compute_metrics(one, m), std::invalid_argument);
    EXPECT_THROW(compute_metrics({}), std::invalid_argument);
}

TEST(Metrics, BestAndWorstAreChosenPerSequenceByRootApe) {
    const Motion gt1 = test::straight_walk(30, 15.0f), gt2 = test::straight_walk(30, 10.0f);
    const Motion s10 = test::straight_walk(30, 10.0f), s13 = test::straight_walk(30, 13.0f),
                 s15 = test::straight_walk(30, 15.0f), s21 = test::straight_walk(30, 21.0f);
    const MultiSampleMetrics r = compute_multi_sample_metrics({&gt1, &gt2}, {{&s10, &s13, &s21}, {&s15, &s10, &s13}});
    EXPECT_EQ(r.best_index, (std::vector<int>{1, 1}));   // 13 for 15, 10 for 10
    EXPECT_EQ(r.worst_index, (std::vector<int>{2, 0}));  // 21 (6 off) for 15, 15 (5 off) for 10
    const double k = 29.0 / 2.0 / 1000.0;  // mean of t over 0..29, in metres per unit of speed
    EXPECT_NEAR(r.best.ape.root, (2.0 + 0.0) * k / 2.0, 1e-6);
    EXPECT_NEAR(r.worst.ape.root, (6.0 + 5.0) * k / 2.0, 1e-6);
    EXPECT_NEAR(r.average.ape.root, (5.0 + 2.0 + 6.0 + 5.0 + 0.0 + 3.0) * k / 6.0, 1e-6);
    EXPECT_EQ(r.average.sequences, 6);
    // Sample k of each sequence, pooled: as the pairs of that index evaluated on their own.
    ASSERT_EQ(r.by_index.size(), 3u);
    EXPECT_NEAR(r.by_index[0].ape.root, (5.0 + 5.0) * k / 2.0, 1e-6);
    EXPECT_NEAR(r.by_index[2].ape.root, compute_metrics({{&gt1, &s21}, {&gt2, &s13}}).ape.root, 1e-12);
    EXPECT_EQ(r.by_index[1].sequences, 2);
    EXPECT_LE(r.best.ape.root, r.average.ape.root);
    EXPECT_GE(r.worst.ape.root, r.average.ape.root);
    EXPECT_THROW(compute_multi_sample_metrics({&gt1}, {{}}), std::invalid_argument);
}

TEST(Metrics, DiversityIsTheMeanPairwiseCanonicalDistance) {
    const Motion a = test::wandering_motion(30, 12);
    EXPECT_EQ(sample_diversity({&a}), 0.0);
    EXPECT_NEAR(sample_diversity({&a, &a, &a}), 0.0, 1e-12);
    // A copy with every non-root joint shifted by d = 0.05 m: 20 of 21 joints d apart per frame.
    const Motion b = offset(a, glm::vec3(50.0f, 0.0f, 0.0f), false, true);
    EXPECT_NEAR(sample_diversity({&a, &b}), 0.05 * 20.0 / 21.0, 1e-6);
    // Three samples a, a, b: pairs (a,a) = 0, (a,b), (a,b): two thirds of that.
    EXPECT_NEAR(sample_diversity({&a, &a, &b}), 2.0 / 3.0 * 0.05 * 20.0 / 21.0, 1e-6);
    // Translating a sample does not make it more diverse.
    const Motion c = offset(a, glm::vec3(900.0f, 0.0f, 100.0f), true, true);
    EXPECT_NEAR(sample_diversity({&a, &c}), 0.0, 1e-6);
}

}  // namespace
}  // namespace tv
