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
#include "tests/image_compare.h"

namespace tv::test {

constexpr int kChannelTolerance = 4;
constexpr double kMaxFailingFraction = 0.001;

// The renderer's pass rule on compare_images (tests/image_compare.h).
inline ImageDiff compare_to_golden(const Image& actual, const Image& expected) {
    return compare_images(actual, expected, kChannelTolerance);
}
inline bool passes_golden(const ImageDiff& d) { return d.same_size && d.failing_fraction() <= kMaxFailingFraction; }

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
    const ImageDiff d = compare_to_golden(actual, expected);
    if (!passes_golden(d)) {
        const std::filesystem::path out = std::filesystem::current_path() / "golden_failures";
        std::filesystem::create_directories(out);
        write_png((out / (name + ".actual.png")).string(), actual);
        write_png((out / (name + ".expected.png")).string(), expected);
        if (d.same_size) write_png((out / (name + ".diff.png")).string(), d.diff);
        ADD_FAILURE() << "golden '" << name << "' differs: " << d.failing << " of " << d.compared << " pixels ("
                      << 100.0 * d.failing_fraction() << " %, limit " << 100.0 * kMaxFailingFraction
                      << " %) off by more than " << kChannelTolerance << "/255, max error " << d.max_channel_error
                      << (d.same_size ? "" : " (size differs)") << "; images in " << out.string()
                      << (golden_renderer != renderer ? " [GL RENDERER MISMATCH, see above]" : "");
    }
}

}  // namespace tv::test
