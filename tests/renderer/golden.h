// golden.h: golden-image comparison for the renderer tests.
//
// Compares decoded pixels, never PNG bytes: a pixel fails when any channel is more than
// kChannelTolerance/255 off, and an image fails when more than kMaxFailingFraction of its pixels
// fail (Filament's rule: 5/255 and 0.1 %, here 4/255). Goldens are tests/renderer/goldens/NAME.png
// with NAME.renderer holding the GL renderer string that made them: a different renderer is
// reported loudly (the tolerances are not loosened for it). On failure, NAME.actual.png,
// NAME.expected.png and NAME.diff.png go to golden_failures/ under the test's working directory.
// Only UPDATE_GOLDENS=1 rewrites goldens.
#pragma once

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "motion/file_io.h"
#include "renderer/offscreen.h"

namespace tv::test {

constexpr int kChannelTolerance = 4;
constexpr double kMaxFailingFraction = 0.001;

struct ImageDiff {
    bool same_size = false;
    long long failing = 0;
    long long total = 0;
    int max_channel_error = 0;
    double failing_fraction() const { return total ? static_cast<double>(failing) / total : 1.0; }
    bool passes() const { return same_size && failing_fraction() <= kMaxFailingFraction; }
};

inline ImageDiff compare_images(const Image& actual, const Image& expected, Image* diff_out = nullptr) {
    ImageDiff d;
    d.same_size = actual.width == expected.width && actual.height == expected.height;
    if (!d.same_size) return d;
    d.total = static_cast<long long>(actual.width) * actual.height;
    Image diff = actual;
    for (long long i = 0; i < d.total; ++i) {
        int worst = 0;
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(actual.rgb[i * 3 + c]) - int(expected.rgb[i * 3 + c])));
        d.max_channel_error = std::max(d.max_channel_error, worst);
        const bool fail = worst > kChannelTolerance;
        if (fail) ++d.failing;
        // Diff image: failing pixels red, passing ones a faint grey copy of the expected image.
        for (int c = 0; c < 3; ++c)
            diff.rgb[i * 3 + c] = fail ? (c == 0 ? 255 : 0) : static_cast<std::uint8_t>(200 + expected.rgb[i * 3 + c] / 5);
    }
    if (diff_out) *diff_out = diff;
    return d;
}

inline std::string golden_dir() { return std::string(TEMOS_VIZ_SOURCE_DIR) + "/tests/renderer/goldens"; }

inline bool update_goldens() {
    const char* v = std::getenv("UPDATE_GOLDENS");
    return v && std::string(v) == "1";
}

inline std::string read_or_empty(const std::string& path) {
    if (!std::filesystem::exists(path)) return "";
    std::string s = read_file(path);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    return s;
}

// Loads the golden NAME (fails the test with instructions when it is missing).
inline bool load_golden(const std::string& name, Image& golden, std::string& golden_renderer) {
    const std::string png = golden_dir() + "/" + name + ".png";
    if (!std::filesystem::exists(png)) {
        ADD_FAILURE() << "golden " << png << " is missing: run this test once with UPDATE_GOLDENS=1";
        return false;
    }
    golden = decode_png(read_file(png), png);
    golden_renderer = read_or_empty(golden_dir() + "/" + name + ".renderer");
    return true;
}

// The golden check: update, or compare (and write actual/expected/diff on failure).
inline void expect_matches_golden(const std::string& name, const Image& actual, const std::string& renderer) {
    const std::string png = golden_dir() + "/" + name + ".png";
    if (update_goldens()) {
        write_png(png, actual);
        write_file_atomically(golden_dir() + "/" + name + ".renderer", renderer + "\n");
        std::cout << "[golden] UPDATED " << png << " (renderer: " << renderer << ")\n";
        return;
    }
    Image expected;
    std::string golden_renderer;
    if (!load_golden(name, expected, golden_renderer)) return;
    if (golden_renderer != renderer) {
        std::cerr << "\n*****************************************************************\n"
                  << "* GL RENDERER MISMATCH for golden '" << name << "'\n"
                  << "*   golden made with: " << (golden_renderer.empty() ? "(unknown)" : golden_renderer) << "\n"
                  << "*   this run uses:    " << renderer << "\n"
                  << "* Goldens are pinned to Debian's Mesa llvmpipe; differences below may come\n"
                  << "* from the rasteriser, not from the code. Tolerances are NOT loosened.\n"
                  << "*****************************************************************\n";
    }
    Image diff;
    const ImageDiff d = compare_images(actual, expected, &diff);
    if (!d.passes()) {
        const std::filesystem::path out = std::filesystem::current_path() / "golden_failures";
        std::filesystem::create_directories(out);
        write_png((out / (name + ".actual.png")).string(), actual);
        write_png((out / (name + ".expected.png")).string(), expected);
        if (d.same_size) write_png((out / (name + ".diff.png")).string(), diff);
        ADD_FAILURE() << "golden '" << name << "' differs: " << d.failing << " of " << d.total << " pixels ("
                      << 100.0 * d.failing_fraction() << " %, limit " << 100.0 * kMaxFailingFraction
                      << " %) off by more than " << kChannelTolerance << "/255, max error " << d.max_channel_error
                      << (d.same_size ? "" : " (size differs)") << "; images in " << out.string()
                      << (golden_renderer != renderer ? " [GL RENDERER MISMATCH, see above]" : "");
    }
}

}  // namespace tv::test
