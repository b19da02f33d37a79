// Tests of decimation, x8 upsampling and arbitrary-rate resampling.
#include "motion/resample.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace tv {
namespace {

// Joint j of frame t moves linearly in time: p = (j + v t, 2 j, -3 j + w t) with t in seconds,
// so any linear resampling must reproduce it exactly.
Motion linear_motion(int frames, float fps) {
    Motion m = make_motion(frames, fps);
    m.label = "lin";
    m.provenance.source = "synthetic";
    for (int t = 0; t < frames; ++t)
        for (int j = 0; j < kNumJoints; ++j) {
            const double s = t / static_cast<double>(fps);
            m.at(t, j) = glm::vec3(static_cast<float>(j + 100.0 * s), 2.0f * j, static_cast<float>(-3.0 * j + 37.0 * s));
        }
    return m;
}

void expect_linear(const Motion& m, double tol) {
    for (int t = 0; t < m.frames(); ++t)
        for (int j = 0; j < kNumJoints; ++j) {
            const double s = t / static_cast<double>(m.fps);
            EXPECT_NEAR(m.at(t, j).x, j + 100.0 * s, tol) << t << " " << j;
            EXPECT_NEAR(m.at(t, j).y, 2.0 * j, tol);
            EXPECT_NEAR(m.at(t, j).z, -3.0 * j + 37.0 * s, tol);
        }
}

TEST(Resample, DecimateKeepsEveryEighthFrame) {
    const Motion m = linear_motion(100, kKitFps);
    const Motion d = decimate(m);
    EXPECT_EQ(d.frames(), 13);  // frames 0, 8, ..., 96
    EXPECT_FLOAT_EQ(d.fps, kTemosFps);
    for (int i = 0; i < d.frames(); ++i)
        for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(d.at(i, j), m.at(8 * i, j));
    EXPECT_EQ(d.label, "lin");
    EXPECT_EQ(d.provenance.source, "synthetic");
    EXPECT_EQ(decimate(linear_motion(97, kKitFps)).frames(), 13);
    EXPECT_EQ(decimate(linear_motion(96, kKitFps)).frames(), 12);
    EXPECT_EQ(decimate(make_motion(0, kKitFps)).frames(), 0);
    EXPECT_THROW(decimate(m, 0), std::invalid_argument);
}

TEST(Resample, UpsampleGivesTMinusOneTimesEightPlusOneFrames) {
    const Motion m = linear_motion(6, kTemosFps);
    const Motion u = upsample_linear(m);
    EXPECT_EQ(u.frames(), 41);
    EXPECT_FLOAT_EQ(u.fps, kKitFps);
    EXPECT_FLOAT_EQ(u.duration_seconds(), m.duration_seconds());
    for (int i = 0; i < m.frames(); ++i)
        for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(u.at(8 * i, j), m.at(i, j));
    // Midpoints are the averages of their neighbours.
    EXPECT_NEAR(u.at(4, 7).x, 0.5 * (m.at(0, 7).x + m.at(1, 7).x), 1e-4);
    expect_linear(u, 1e-3);
    EXPECT_EQ(upsample_linear(linear_motion(1, kTemosFps)).frames(), 1);
    // Decimating the upsampled motion gives the original back.
    const Motion back = decimate(u);
    ASSERT_EQ(back.frames(), m.frames());
    for (size_t i = 0; i < m.joints.size(); ++i) EXPECT_EQ(back.joints[i], m.joints[i]);
}

TEST(Resample, IntegerRatiosMatchDecimateAndUpsample) {
    const Motion m = linear_motion(161, kKitFps);
    const Motion a = resample_linear(m, kTemosFps), b = decimate(m);
    ASSERT_EQ(a.frames(), b.frames());
    for (size_t i = 0; i < a.joints.size(); ++i) EXPECT_EQ(a.joints[i], b.joints[i]);
    const Motion s = linear_motion(9, kTemosFps);
    const Motion c = resample_linear(s, kKitFps), d = upsample_linear(s);
    ASSERT_EQ(c.frames(), d.frames());
    for (size_t i = 0; i < c.joints.size(); ++i)
        EXPECT_NEAR(glm::length(c.joints[i] - d.joints[i]), 0.0, 1e-4);
}

TEST(Resample, ArbitraryRatesKeepTheDurationWithoutExtrapolating) {
    // 3 s at 30 fps (91 frames) -> 12.5 fps: times 0, 0.08, ..., 2.96 s: 38 frames.
    const Motion bvh = linear_motion(91, 30.0f);
    const Motion r = resample_linear(bvh, kTemosFps);
    EXPECT_EQ(r.frames(), 38);
    EXPECT_FLOAT_EQ(r.fps, kTemosFps);
    EXPECT_LE(r.duration_seconds(), bvh.duration_seconds() + 1e-6);
    EXPECT_GT(r.duration_seconds(), bvh.duration_seconds() - 1.0 / kTemosFps);
    expect_linear(r, 1e-3);
    // 12.5 -> 24, 25, 30 fps for export.
    const Motion g = linear_motion(61, kTemosFps);  // 4.8 s
    for (float fps : {24.0f, 25.0f, 30.0f}) {
        const Motion o = resample_linear(g, fps);
        EXPECT_EQ(o.frames(), static_cast<int>(std::floor(4.8 * fps + 1e-6)) + 1) << fps;
        EXPECT_NEAR(o.duration_seconds(), 4.8, 1.0 / fps);
        expect_linear(o, 1e-3);
        // The first frame is the input's first frame; the last is the input's last when the
        // duration is a whole number of output frames (4.8 s at 25 and 30 fps).
        EXPECT_EQ(o.at(0, 3), g.at(0, 3));
        if (fps != 24.0f) EXPECT_NEAR(glm::length(o.at(o.frames() - 1, 3) - g.at(60, 3)), 0.0, 1e-3);
    }
    EXPECT_EQ(resample_linear(linear_motion(1, 30.0f), kTemosFps).frames(), 1);
    EXPECT_EQ(resample_linear(make_motion(0, 30.0f), kTemosFps).frames(), 0);
    EXPECT_THROW(resample_linear(bvh, 0.0f), std::invalid_argument);
    EXPECT_THROW(resample_linear(bvh, -3.0f), std::invalid_argument);
    // Long motions: one hour at 100 Hz gives exactly the 12.5-fps frame count.
    EXPECT_EQ(resample_linear(make_motion(360'001, kKitFps), kTemosFps).frames(), 45'001);
    // A corrupt rate (e.g. a BVH Frame Time of 1e-9 s) fails instead of allocating terabytes.
    Motion fast = linear_motion(3, 1e-6f);
    EXPECT_THROW(resample_linear(fast, 100.0f), std::length_error);
}

}  // namespace
}  // namespace tv
