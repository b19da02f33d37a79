// timeline.cpp: see timeline.h.
#include "app/state/timeline.h"

#include <algorithm>
#include <cmath>

namespace tv {

namespace {
// A frame boundary computed from time can land a hair below the integer; nudge so that
// set_frame(k) followed by frame() gives back k exactly.
constexpr double kFrameEpsilon = 1e-6;
}  // namespace

void Timeline::set_length(int frames, float fps) {
    frames_ = std::max(frames, 0);
    fps_ = fps > 0.0f ? fps : 12.5f;
    time_ = std::clamp(time_, 0.0, loop_ ? frames_ / static_cast<double>(fps_) : duration());
    if (frames_ > 0 && time_ >= frames_ / static_cast<double>(fps_)) time_ = duration();
}

bool Timeline::advance(double dt_seconds) {
    if (!playing_ || frames_ <= 1 || dt_seconds <= 0.0) return false;
    const int before = frame();
    time_ += dt_seconds * speed_;
    if (loop_) {
        // One frame period past the last frame returns to frame 0, so a loop shows every frame for
        // the same time.
        const double period = frames_ / static_cast<double>(fps_);
        time_ = std::fmod(time_, period);
    } else if (time_ > duration()) {
        time_ = duration();
        playing_ = false;
    }
    return frame() != before;
}

void Timeline::play() {
    // Play at the end of a non-looping timeline starts over, as every media player does.
    if (!loop_ && frames_ > 0 && frame() >= frames_ - 1) time_ = 0.0;
    playing_ = true;
}

void Timeline::pause() { playing_ = false; }

void Timeline::toggle_play() {
    if (playing_) pause();
    else play();
}

void Timeline::step(int delta) {
    playing_ = false;
    if (frames_ <= 0) return;
    int f = frame() + delta;
    if (loop_) f = ((f % frames_) + frames_) % frames_;
    set_frame(f);
}

void Timeline::set_frame(int frame) {
    if (frames_ <= 0) {
        time_ = 0.0;
        return;
    }
    frame = std::clamp(frame, 0, frames_ - 1);
    time_ = frame / static_cast<double>(fps_);
}

void Timeline::set_speed(float speed) { speed_ = std::clamp(speed, kSpeeds[0], kSpeeds[kNumSpeeds - 1]); }

void Timeline::speed_up() {
    for (float s : kSpeeds)
        if (s > speed_ + 1e-4f) {
            speed_ = s;
            return;
        }
}

void Timeline::speed_down() {
    for (int i = kNumSpeeds - 1; i >= 0; --i)
        if (kSpeeds[i] < speed_ - 1e-4f) {
            speed_ = kSpeeds[i];
            return;
        }
}

int Timeline::frame() const {
    if (frames_ <= 0) return 0;
    const int f = static_cast<int>(std::floor(time_ * fps_ + kFrameEpsilon));
    return std::clamp(f, 0, frames_ - 1);
}

int Timeline::clamp_frame(int motion_frames) const {
    if (motion_frames <= 0) return 0;
    return std::min(frame(), motion_frames - 1);
}

}  // namespace tv
