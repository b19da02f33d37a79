// resample.cpp: decimation, integer upsampling and arbitrary-rate linear resampling.
#include "motion/resample.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tv {
namespace {

// Longest output we agree to allocate (about 5 GB of joints; 28 hours at 100 fps): a corrupt
// frame rate or frame count must fail cleanly instead of exhausting memory.
constexpr double kMaxOutputFrames = 20'000'000.0;

void check_size(double frames, const char* what) {
    if (!(frames <= kMaxOutputFrames))
        throw std::length_error(std::string(what) + ": the result would have more than 20 million frames");
}

// Copies everything but the joints (label, provenance) and sets the new rate and length.
Motion like(const Motion& src, int frames, float fps) {
    Motion m = src;
    m.fps = fps;
    m.joints.assign(static_cast<size_t>(frames) * kNumJoints, glm::vec3(0.0f));
    return m;
}

// Linear blend of frames a and a+1 of src at weight w (double, to keep long clips exact).
void blend_into(const Motion& src, int a, double w, Motion& dst, int out_frame) {
    const int T = src.frames();
    const int b = std::min(a + 1, T - 1);
    for (int j = 0; j < kNumJoints; ++j) {
        const glm::dvec3 pa(src.at(a, j)), pb(src.at(b, j));
        dst.at(out_frame, j) = glm::vec3(pa + (pb - pa) * w);
    }
}

}  // namespace

Motion decimate(const Motion& motion, int factor) {
    if (factor < 1) throw std::invalid_argument("decimate: factor must be >= 1");
    const int T = motion.frames();
    const int out = T == 0 ? 0 : (T - 1) / factor + 1;
    Motion m = like(motion, out, motion.fps / static_cast<float>(factor));
    for (int i = 0; i < out; ++i)
        for (int j = 0; j < kNumJoints; ++j) m.at(i, j) = motion.at(i * factor, j);
    return m;
}

Motion upsample_linear(const Motion& motion, int factor) {
    if (factor < 1) throw std::invalid_argument("upsample_linear: factor must be >= 1");
    const int T = motion.frames();
    check_size(T == 0 ? 0.0 : (T - 1.0) * factor + 1.0, "upsample_linear");
    const int out = T == 0 ? 0 : (T - 1) * factor + 1;
    Motion m = like(motion, out, motion.fps * static_cast<float>(factor));
    for (int i = 0; i < out; ++i) blend_into(motion, i / factor, static_cast<double>(i % factor) / factor, m, i);
    return m;
}

Motion resample_linear(const Motion& motion, float target_fps) {
    if (!(target_fps > 0.0f) || !std::isfinite(target_fps))
        throw std::invalid_argument("resample_linear: target fps must be positive");
    if (!(motion.fps > 0.0f)) throw std::invalid_argument("resample_linear: motion fps must be positive");
    const int T = motion.frames();
    if (T == 0) return like(motion, 0, target_fps);
    // Position of output frame i in input frames: i * ratio. Keep every i with i * ratio <= T - 1
    // (with a tolerance of 1e-6 output frames so that rounding cannot drop the frame that lands
    // exactly on the end, e.g. 100 -> 12.5 fps).
    const double ratio = static_cast<double>(motion.fps) / static_cast<double>(target_fps);
    const double last = static_cast<double>(T - 1);
    const double span = std::floor(last / ratio + 1e-6);  // last output index
    check_size(span + 1.0, "resample_linear");
    const int out = static_cast<int>(span) + 1;
    Motion m = like(motion, out, target_fps);
    for (int i = 0; i < out; ++i) {
        double pos = std::min(i * ratio, last);
        int a = static_cast<int>(std::floor(pos));
        double w = pos - a;
        // Snap positions within rounding noise of a frame onto it, so integer ratios copy frames.
        if (w > 1.0 - 1e-9) { ++a; w = 0.0; }
        if (w < 1e-9) w = 0.0;
        if (a >= T - 1) { a = T - 1; w = 0.0; }
        blend_into(motion, a, w, m, i);
    }
    return m;
}

}  // namespace tv
