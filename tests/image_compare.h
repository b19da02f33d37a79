// image_compare.h: the one pixel comparison of the image tests: the renderer goldens
// (tests/renderer/golden.h) and the window's screenshot (tests/app/gui_smoke_test.cpp). It compares
// decoded pixels, never PNG bytes; each caller sets its own tolerances and says why where it does.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>

#include "renderer/offscreen.h"

namespace tv::test {

struct PixelRect {
    int x = 0, y = 0, w = 0, h = 0;
    bool contains(int px, int py) const { return px >= x && px < x + w && py >= y && py < y + h; }
};

struct ImageDiff {
    bool same_size = false;
    long long failing = 0;   // compared pixels with a channel off by more than the tolerance
    long long compared = 0;
    int max_channel_error = 0;
    double mean_abs = 0;     // mean channel difference over the compared pixels, in 1/255
    Image diff;              // failing pixels red, passing ones a faint grey copy of `expected`,
                             // skipped ones dark blue
    double failing_fraction() const { return compared ? static_cast<double>(failing) / compared : 1.0; }
};

// A pixel fails when any channel differs by more than `channel_tolerance`/255; pixels inside `skip`
// are not compared. Images of different sizes compare as nothing (same_size false).
inline ImageDiff compare_images(const Image& actual, const Image& expected, int channel_tolerance,
                                const PixelRect& skip = {}) {
    ImageDiff d;
    d.same_size = actual.width == expected.width && actual.height == expected.height;
    if (!d.same_size) return d;
    d.diff = actual;
    double sum = 0;
    const long long pixels = static_cast<long long>(actual.width) * actual.height;
    for (long long i = 0; i < pixels; ++i) {
        std::uint8_t* out = &d.diff.rgb[i * 3];
        if (skip.contains(static_cast<int>(i % actual.width), static_cast<int>(i / actual.width))) {
            out[0] = out[1] = 0;
            out[2] = 80;
            continue;
        }
        ++d.compared;
        int worst = 0;
        for (int c = 0; c < 3; ++c) {
            const int delta = std::abs(int(actual.rgb[i * 3 + c]) - int(expected.rgb[i * 3 + c]));
            worst = std::max(worst, delta);
            sum += delta;
        }
        d.max_channel_error = std::max(d.max_channel_error, worst);
        const bool fail = worst > channel_tolerance;
        if (fail) ++d.failing;
        for (int c = 0; c < 3; ++c)
            out[c] = fail ? (c == 0 ? 255 : 0) : static_cast<std::uint8_t>(200 + expected.rgb[i * 3 + c] / 5);
    }
    d.mean_abs = d.compared ? sum / (3.0 * static_cast<double>(d.compared)) : 0.0;
    return d;
}

}  // namespace tv::test
