// timeline.h: the playback clock shared by every sample on screen (play, pause, step, scrub, speed,
// loop). Plain C++ with no GL or ImGui: the window drives it once per frame, the tests drive it with
// fixed time steps.
//
// Time is kept in seconds rather than frames so that speed x0.25 plays smoothly between 12.5-fps
// frames; frame() is the frame on screen. All samples read the same time: a shorter sample holds its
// last pose (clamp_frame), so N samples stay in sync however long each one is.
#pragma once

namespace tv {

class Timeline {
public:
    // Speeds offered by the UI, slowest first.
    static constexpr float kSpeeds[] = {0.25f, 0.5f, 1.0f, 2.0f, 4.0f};
    static constexpr int kNumSpeeds = 5;

    // Number of frames of the longest motion, at `fps`. Keeps the current time when it still fits
    // (a new generation of the same length keeps its place), clamps it otherwise.
    void set_length(int frames, float fps);

    // Advances by `dt` wall seconds times the speed when playing. At the end it wraps when looping,
    // otherwise stops on the last frame. Returns true when the frame on screen changed.
    bool advance(double dt_seconds);

    void play();
    void pause();
    void toggle_play();
    // Pauses and moves by `delta` frames (arrow keys); wraps when looping, clamps otherwise.
    void step(int delta);
    // Jumps to a frame (scrub slider), clamped to the length. Does not change play state.
    void set_frame(int frame);
    void set_speed(float speed);  // clamped to [0.25, 4]
    void set_loop(bool loop) {
        loop_ = loop;
        if (!loop_ && time_ > duration()) time_ = duration();
    }
    // Moves one entry up or down kSpeeds (keyboard + / -).
    void speed_up();
    void speed_down();

    int frame() const;          // frame on screen, in [0, frames-1] (0 when empty)
    int frames() const { return frames_; }
    // Seconds since frame 0. While looping it runs up to one frame period past the last frame, so the
    // last frame is shown as long as the others; readouts show frame() / fps.
    double time() const { return time_; }
    double duration() const { return frames_ > 0 ? (frames_ - 1) / static_cast<double>(fps_) : 0.0; }
    float fps() const { return fps_; }
    float speed() const { return speed_; }
    bool playing() const { return playing_; }
    bool loop() const { return loop_; }

    // The frame a motion of `motion_frames` shows at the current time (holds its last pose).
    int clamp_frame(int motion_frames) const;

private:
    int frames_ = 0;
    float fps_ = 12.5f;
    double time_ = 0.0;
    float speed_ = 1.0f;
    bool playing_ = true;
    bool loop_ = true;
};

}  // namespace tv
