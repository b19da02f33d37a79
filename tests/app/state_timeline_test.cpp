// Timeline: play/pause, stepping, scrubbing, speed and loop behave like a media player's, and every
// sample reads the same clock.
#include <gtest/gtest.h>

#include "app/state/timeline.h"

namespace tv {
namespace {

constexpr double kFrame = 1.0 / 12.5;  // 0.08 s

TEST(Timeline, AdvancesByWallTimeTimesSpeed) {
    Timeline t;
    t.set_length(50, 12.5f);
    t.play();
    EXPECT_EQ(t.frame(), 0);
    EXPECT_TRUE(t.advance(kFrame * 3));
    EXPECT_EQ(t.frame(), 3);
    t.set_speed(0.25f);
    EXPECT_FALSE(t.advance(kFrame));  // a quarter of a frame: same frame on screen
    EXPECT_EQ(t.frame(), 3);
    EXPECT_TRUE(t.advance(kFrame * 3));
    EXPECT_EQ(t.frame(), 4);
    t.set_speed(4.0f);
    t.advance(kFrame * 2);
    EXPECT_EQ(t.frame(), 12);
}

TEST(Timeline, LoopsBackToZeroAndEveryFrameGetsItsTime) {
    Timeline t;
    t.set_length(10, 12.5f);
    t.set_loop(true);
    t.play();
    t.advance(kFrame * 9.5);
    EXPECT_EQ(t.frame(), 9);  // the last frame is shown for a full period, not skipped
    t.advance(kFrame * 0.6);
    EXPECT_EQ(t.frame(), 0);
    EXPECT_TRUE(t.playing());
}

TEST(Timeline, StopsAtTheEndWithoutLoopAndPlayRestarts) {
    Timeline t;
    t.set_length(10, 12.5f);
    t.set_loop(false);
    t.play();
    t.advance(5.0);
    EXPECT_EQ(t.frame(), 9);
    EXPECT_FALSE(t.playing());
    t.play();
    EXPECT_EQ(t.frame(), 0);
    EXPECT_TRUE(t.playing());
}

TEST(Timeline, StepPausesAndWrapsOnlyWhenLooping) {
    Timeline t;
    t.set_length(10, 12.5f);
    t.play();
    t.step(1);
    EXPECT_FALSE(t.playing());
    EXPECT_EQ(t.frame(), 1);
    t.step(-2);
    EXPECT_EQ(t.frame(), 9);  // loop on: wraps
    t.set_loop(false);
    t.step(3);
    EXPECT_EQ(t.frame(), 9);  // clamped
    t.set_frame(0);
    t.step(-1);
    EXPECT_EQ(t.frame(), 0);
}

TEST(Timeline, ScrubIsExactAndClamped) {
    Timeline t;
    t.set_length(60, 12.5f);
    for (int f = 0; f < 60; ++f) {
        t.set_frame(f);
        ASSERT_EQ(t.frame(), f) << "set_frame/frame round trip at " << f;
    }
    t.set_frame(500);
    EXPECT_EQ(t.frame(), 59);
    EXPECT_NEAR(t.time(), 59 * kFrame, 1e-9);
    EXPECT_NEAR(t.duration(), 59 * kFrame, 1e-9);
    t.set_frame(-4);
    EXPECT_EQ(t.frame(), 0);
}

TEST(Timeline, ShorterSamplesHoldTheirLastPose) {
    Timeline t;
    t.set_length(100, 12.5f);
    t.set_frame(70);
    EXPECT_EQ(t.clamp_frame(100), 70);
    EXPECT_EQ(t.clamp_frame(40), 39);
    EXPECT_EQ(t.clamp_frame(0), 0);
}

TEST(Timeline, NewLengthKeepsThePlaceWhenItFits) {
    Timeline t;
    t.set_length(100, 12.5f);
    t.set_frame(30);
    t.set_length(100, 12.5f);
    EXPECT_EQ(t.frame(), 30);
    t.set_length(20, 12.5f);
    EXPECT_EQ(t.frame(), 19);
    t.set_length(0, 12.5f);
    EXPECT_EQ(t.frame(), 0);
    EXPECT_FALSE(t.advance(1.0));
}

TEST(Timeline, SpeedStepsThroughThePresets) {
    Timeline t;
    EXPECT_FLOAT_EQ(t.speed(), 1.0f);
    t.speed_up();
    EXPECT_FLOAT_EQ(t.speed(), 2.0f);
    t.speed_up();
    t.speed_up();
    EXPECT_FLOAT_EQ(t.speed(), 4.0f);
    for (int i = 0; i < 6; ++i) t.speed_down();
    EXPECT_FLOAT_EQ(t.speed(), 0.25f);
    t.set_speed(10.0f);
    EXPECT_FLOAT_EQ(t.speed(), 4.0f);
}

}  // namespace
}  // namespace tv
