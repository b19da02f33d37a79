// The real window under xvfb-run: the app is driven by a --gui-script (type a prompt, generate,
// wait for the worker, move the timeline and the interpolation slider, screenshot, quit), and the
// test checks the exit code, that the samples were generated and shown, and the screenshot against
// a golden image: the panels (text, widgets, layout, the latent map) pixel for pixel within a
// tolerance for text; the 3D viewport only for bodies drawn in colour, since its exact pixels are
// the renderer's to pin (tests/renderer goldens) and change whenever the renderer improves.
//
// Model: the shipped default model (assets/default-model) when it exists; otherwise a random-weights
// bundle of the official architecture made with the project's Python tools (tools/temos_reference.py
// + tools/convert_temos_checkpoint.py, Debian's python3-torch), cached between runs. Each model has
// its own golden. Skips with a message when xvfb-run (or, for the fallback, python3-torch) is absent.
//
// Goldens: tests/app/gui_goldens/smoke_<model>_<fingerprint>.png, with the GL renderer string that
// made them in the matching .renderer.txt. The fingerprint (of config.json and the weights)
// ties a golden to one set of weights: a retrained default model needs a new golden, made by looking
// at its screenshot and running with UPDATE_GOLDENS=1. A missing golden fails, as a missing renderer
// golden does (a skip would let a new model land with its window never compared). On a mismatch the
// actual, expected and diff images are written next to the test output.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "motion/file_io.h"
#include "renderer/offscreen.h"
#include "tests/app/random_bundle.h"
#include "tests/image_compare.h"
#include "tests/test_support.h"

namespace fs = std::filesystem;

namespace tv {
namespace {

bool have_program(const std::string& name) { return test::run_command("command -v " + name + " >/dev/null") == 0; }

using test::PixelRect;

// Text is drawn by the same ImGui build with the same font atlas on the same rasteriser, so glyphs
// match exactly; what may move is antialiased edges of text and capsules by a pixel when a value
// shifts in the last decimal (e.g. a fact of 1.0000001 vs 1). 24/255 per channel ignores soft edge
// changes; 1.5 % of pixels allows a few glyph-width shifts (one line of text ~0.4 %) but not a
// missing panel, a missing skeleton (~3 %) or a different layout.
constexpr int kChannelTolerance = 24;
constexpr double kMaxFailingFraction = 0.015;
constexpr double kMaxMeanAbs = 2.0;

// Fraction of a rectangle's pixels in clear colour (channel spread > 80): the tinted bodies and
// contact markers; the stage (background, floor, grid, shadows) is grey.
double coloured_fraction(const Image& im, const PixelRect& r) {
    size_t n = 0, total = 0;
    for (int y = r.y; y < r.y + r.h && y < im.height; ++y)
        for (int x = r.x; x < r.x + r.w && x < im.width; ++x) {
            const std::uint8_t* p = &im.rgb[(static_cast<size_t>(y) * im.width + x) * 3];
            const int spread = std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]});
            n += spread > 80;
            ++total;
        }
    return total ? static_cast<double>(n) / static_cast<double>(total) : 0.0;
}

// FNV-1a over config.json without its free-text provenance (which names the folders the bundle was
// made from) and over the weights' bytes: the same weights give the same golden on any machine.
std::string model_fingerprint(const std::string& dir) {
    nlohmann::json config = nlohmann::json::parse(read_file(dir + "/config.json"));
    // Not the model: the provenance is prose, and the training sentences are the window's data
    // (the latent map's grey points), which the golden itself checks.
    config.erase("provenance");
    config.erase("texts");
    std::uint32_t h = 2166136261u;
    auto add = [&h](const char* data, size_t n) {
        for (size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 16777619u;
    };
    const std::string c = config.dump();
    add(c.data(), c.size());
    std::vector<fs::path> weights;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().extension() == ".safetensors") weights.push_back(entry.path());
    std::sort(weights.begin(), weights.end());
    std::vector<char> buf(1 << 20);
    for (const fs::path& w : weights) {
        std::ifstream in(w, std::ios::binary);
        while (in) {
            in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
            add(buf.data(), static_cast<size_t>(in.gcount()));
        }
    }
    char hex[16];
    std::snprintf(hex, sizeof hex, "%08x", h);
    return hex;
}

std::string line_after(const std::string& text, const std::string& prefix) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
    return "";
}

TEST(GuiSmoke, GenerateScrubInterpolateScreenshot) {
    if (!have_program("xvfb-run") || !have_program("Xvfb")) GTEST_SKIP() << "skipped: xvfb-run/Xvfb not installed (apt-get install xvfb xauth)";
    std::string model = test::shipped_default_model(), why_not;
    const std::string model_name = model.empty() ? "random" : "default";
    if (model.empty()) model = test::official_random_bundle(&why_not);
    if (model.empty()) GTEST_SKIP() << "skipped: no default model, and " << why_not;

    const std::string dir = test::make_temp_dir("gui_smoke");
    const std::string shot = dir + "/smoke.png";
    std::ofstream(dir + "/smoke.script") << "# the smoke test of tests/app/gui_smoke_test.cpp\n"
                                            "size 1280 720\n"
                                            "wait 120\n"
                                            "prompt a person walks forward and waves\n"
                                            "samples 3\n"
                                            "seed 7\n"
                                            "duration 4\n"
                                            "generate\n"
                                            "wait 120\n"
                                            "expect_samples 3\n"
                                            "frame 30\n"
                                            "interp_a a person walks forward\n"
                                            "interp_b a person jumps\n"
                                            "interp_alpha 0.5\n"
                                            "wait 120\n"
                                            "expect_samples 4\n"
                                            "frames 3\n"
                                            "screenshot " + shot + "\n"
                                            "export " + dir + "/samples.glb\n"
                                            "snapshot " + dir + "/viewport.png\n"
                                            "wait 60\n"
                                            "quit\n";
    std::string out;
    const std::string cmd = "XDG_CONFIG_HOME=" + dir + "/config xvfb-run -a -s '-screen 0 1280x720x24' " +
                            std::string(TEMOS_VIZ_BINARY) + " --model " + model + " --gui-script " + dir + "/smoke.script";
    const int code = test::run_command(cmd, &out);
    if (code == 2 && out.find("this build has no window") != std::string::npos)
        GTEST_SKIP() << "skipped: temos-viz was built without the window (TEMOS_VIZ_BUILD_GUI=OFF)";
    ASSERT_EQ(code, 0) << out;
    EXPECT_EQ(line_after(out, "gui-script: samples on screen: "), "4") << out;
    ASSERT_TRUE(fs::exists(shot)) << out;
    EXPECT_FALSE(fs::exists(dir + "/config/temos-viz/settings.json")) << "a script must not write the user's settings";
    // The export and snapshot buttons' code paths: a GLB with the 4 selected motions, a PNG of
    // the viewport alone (smaller than the window).
    ASSERT_TRUE(fs::exists(dir + "/samples.glb")) << out;
    EXPECT_EQ(read_file(dir + "/samples.glb").substr(0, 4), "glTF");
    const Image view = decode_png(read_file(dir + "/viewport.png"), "viewport.png");
    EXPECT_GT(view.width, 320);
    EXPECT_LT(view.width, 1280);

    const Image actual = decode_png(read_file(shot), shot);
    ASSERT_EQ(actual.width, 1280);
    ASSERT_EQ(actual.height, 720);
    const std::string renderer = line_after(out, "gui-script: gl: ");
    PixelRect viewport;
    std::istringstream(line_after(out, "gui-script: viewport: ")) >> viewport.x >> viewport.y >> viewport.w >> viewport.h;
    ASSERT_GT(viewport.w, 200) << out;
    ASSERT_GT(viewport.h, 200) << out;
    // Four bodies in their colours: 8 % of this viewport with the random model, a few % with
    // smaller framings; the empty stage has none.
    EXPECT_GT(coloured_fraction(actual, viewport), 0.005) << "the viewport shows no coloured skeletons";
    const std::string golden = std::string(TEMOS_VIZ_SOURCE_DIR) + "/tests/app/gui_goldens/smoke_" + model_name + "_" +
                               model_fingerprint(model) + ".png";
    const std::string golden_renderer = golden.substr(0, golden.size() - 4) + ".renderer.txt";
    const char* update = std::getenv("UPDATE_GOLDENS");
    if (update && std::string(update) == "1") {
        write_file_atomically(golden, read_file(shot));
        write_file_atomically(golden_renderer, renderer + "\n");
        GTEST_SKIP() << "golden rewritten: " << golden;
    }
    if (!fs::exists(golden)) {
        write_png(dir + "/actual.png", actual);
        FAIL() << "everything but the pixels checked; NO GOLDEN for this model: " << golden << " (look at " << dir
               << "/actual.png, then run with UPDATE_GOLDENS=1 to make it the golden)";
    }
    std::string expected_renderer = read_file(golden_renderer);
    while (!expected_renderer.empty() && std::isspace(static_cast<unsigned char>(expected_renderer.back()))) expected_renderer.pop_back();
    if (expected_renderer != renderer)
        ADD_FAILURE() << "GL RENDERER MISMATCH: golden made with '" << expected_renderer << "', this run uses '" << renderer
                      << "'. Goldens are pinned to Debian's Mesa llvmpipe; pixel differences below may come from that.";
    const Image expected = decode_png(read_file(golden), golden);
    ASSERT_EQ(expected.width, actual.width);
    ASSERT_EQ(expected.height, actual.height);
    const test::ImageDiff d = test::compare_images(actual, expected, kChannelTolerance, viewport);
    if (d.failing_fraction() > kMaxFailingFraction || d.mean_abs > kMaxMeanAbs) {
        write_png(dir + "/actual.png", actual);
        write_png(dir + "/expected.png", expected);
        write_png(dir + "/diff.png", d.diff);
        ADD_FAILURE() << "screenshot differs from " << golden << ": " << d.failing_fraction() * 100 << " % of pixels off by more than "
                      << kChannelTolerance << "/255 (max " << kMaxFailingFraction * 100 << " %), mean " << d.mean_abs
                      << "/255 (max " << kMaxMeanAbs << "); actual, expected and diff in " << dir;
    }
}

TEST(GuiSmoke, BadScriptIsAnInputError) {
    if (!have_program("xvfb-run")) GTEST_SKIP() << "skipped: xvfb-run not installed";
    const std::string dir = test::make_temp_dir("gui_bad_script");
    std::ofstream(dir + "/bad.script") << "prompt a person walks\nfly away\n";
    std::string out;
    const int code = test::run_command("XDG_CONFIG_HOME=" + dir + " xvfb-run -a " + std::string(TEMOS_VIZ_BINARY) +
                                           " --gui-script " + dir + "/bad.script",
                                       &out);
    EXPECT_EQ(code, 2) << out;
    if (out.find("this build has no window") != std::string::npos) return;  // refused before parsing: also exit 2
    EXPECT_NE(out.find("bad.script:2: unknown command 'fly'"), std::string::npos) << out;
}

}  // namespace
}  // namespace tv
