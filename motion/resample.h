// resample.h: frame-rate conversion of motions.
//
// Used by the importers (KIT 100 Hz and BVH at any rate -> the network's 12.5 fps), the exporters
// (12.5 fps -> 24/25/30/100 fps), the metrics (generated 12.5 fps vs ground truth 100 Hz) and the
// NPY output, which like the official sampling scripts is at 100 fps.
//
// Timing convention: frame i of a motion at rate f is at time i / f, so a motion of T frames lasts
// (T - 1) / f seconds (Motion::duration_seconds). Resampling keeps the first frame at t = 0 and
// never extrapolates past the last input frame. Results longer than 20 million frames throw
// std::length_error (a corrupt rate must not exhaust memory).
#pragma once

#include "motion/motion.h"

namespace tv {

// Keeps frames 0, factor, 2*factor, ... (the official every-8th-frame decimation for factor 8):
// ceil(T / factor) frames at fps / factor. The tail after the last kept frame is dropped, so the
// duration can shrink by up to (factor - 1) input frames. Throws std::invalid_argument if factor < 1.
Motion decimate(const Motion& motion, int factor = 8);

// Linear interpolation by an integer factor, as the release's sampling output: (T - 1) * factor + 1
// frames at fps * factor, first and last frames identical to the input, duration preserved exactly.
// A one-frame motion stays one frame. Throws std::invalid_argument if factor < 1.
Motion upsample_linear(const Motion& motion, int factor = 8);

// Linear resampling to any rate: output frame i is at time i / target_fps, for all i with
// i / target_fps <= duration (+ 1e-6 output frames of tolerance against rounding), so the output has
// floor(duration * target_fps) + 1 frames and ends at or before the input's last frame (by less
// than one output frame). When the ratio is an integer the result equals decimate/upsample_linear.
// Throws std::invalid_argument if target_fps <= 0 or the motion's fps <= 0.
Motion resample_linear(const Motion& motion, float target_fps);

}  // namespace tv
