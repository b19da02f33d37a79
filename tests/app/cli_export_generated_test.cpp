// End-to-end export of GENERATED motions: `--model DIR --text ... --samples 3 --export` and an
// interpolation strip, to NPY (the [N,T,21,3] layout of issue 4) and to validated glTF.
// Uses the default model when bundled, else a random bundle of the official architecture made once
// per machine with the project's own tools (tools/temos_reference.py + the converter).
#include <filesystem>

#include <gtest/gtest.h>

#include "motion/gltf_export.h"
#include "motion/npy.h"
#include "tests/app/random_bundle.h"
#include "tests/test_support.h"

namespace tv {
namespace {

namespace fs = std::filesystem;

const std::string kBinary = TEMOS_VIZ_BINARY;
const std::string kSource = TEMOS_VIZ_SOURCE_DIR;

TEST(CliExportGenerated, SamplesAndInterpolationStrip) {
    if (!fs::exists(kBinary)) GTEST_SKIP() << "skipped: " << kBinary << " not built";
    std::string model = test::shipped_default_model(), why_not;
    if (model.empty()) model = test::official_random_bundle(&why_not);
    if (model.empty()) GTEST_SKIP() << "skipped: no default model, and " << why_not;
    const std::string dir = test::make_temp_dir("generated");
    const std::string base = kBinary + " --headless --model " + model + " ";
    std::string out;

    // Three samples of one prompt: float64 [3, (T-1)*8+1, 21, 3] at 100 fps.
    ASSERT_EQ(test::run_command(base + "--text 'a person walks forward' --samples 3 --duration 2s --export " + dir + "/s.npy", &out), 0) << out;
    const NpyArray a = read_npy_file(dir + "/s.npy");
    EXPECT_EQ(a.dtype, NpyDtype::kFloat64);
    ASSERT_EQ(a.shape.size(), 4u);
    EXPECT_EQ(a.shape[0], 3u);
    EXPECT_EQ((a.shape[1] - 1) % 8, 0u) << "not an x8 upsampling of 12.5-fps frames";
    EXPECT_EQ(a.shape[2], 21u);
    EXPECT_EQ(a.shape[3], 3u);

    // The same as glTF: three animations with the prompt and seeds in extras, validated.
    ASSERT_EQ(test::run_command(base + "--text 'a person walks forward' --samples 3 --duration 2s --seed 5 --export " + dir + "/s.glb", &out), 0) << out;
    tinygltf::TinyGLTF loader;
    tinygltf::Model m;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadBinaryFromFile(&m, &err, &warn, dir + "/s.glb")) << err;
    ASSERT_EQ(m.animations.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(m.animations[i].name, "sample_" + std::to_string(i));
        EXPECT_EQ(m.animations[i].extras.Get("text").Get<std::string>(), "a person walks forward");
        EXPECT_TRUE(m.animations[i].extras.Get("seed").IsNumber() || m.animations[i].extras.Get("seed").IsInt());
    }

    // An interpolation strip, exact, resampled to 25 fps.
    ASSERT_EQ(test::run_command(base + "--interpolate 'a person walks' 'a person jumps' --steps 3 --duration 2s --export " + dir +
                                    "/strip.gltf --exact --fps-out 25", &out), 0) << out;
    EXPECT_TRUE(fs::exists(dir + "/strip.bin"));
    const std::string validator = kSource + "/tests/gltf_validator";
    if (!fs::exists(validator + "/node_modules/gltf-validator")) GTEST_SKIP() << "skipped validation: run `cd tests/gltf_validator && npm ci`";
    EXPECT_EQ(test::run_command("node " + validator + "/validate.mjs " + dir + "/s.glb " + dir + "/strip.gltf", &out), 0) << out;
    std::printf("%s", out.c_str());
}

}  // namespace
}  // namespace tv
