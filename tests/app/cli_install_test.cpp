// `cmake --install` lays out bin/temos-viz and share/temos-viz/default-model; the installed binary,
// run from an unrelated folder, finds that model (not the source tree's) and generates with it; a
// copied binary finds the source tree it was configured from.
#include <filesystem>

#include <gtest/gtest.h>

#include "tests/app/cli_support.h"
#include "tests/test_support.h"

namespace tv {
namespace {

namespace fs = std::filesystem;

TEST(CliInstall, InstalledBinaryFindsItsDefaultModel) {
    const fs::path build_dir = fs::path(test::kBinary).parent_path().parent_path();
    if (!fs::exists(build_dir / "cmake_install.cmake")) GTEST_SKIP() << "skipped: no cmake_install.cmake in " << build_dir;
    const std::string prefix = test::make_temp_dir("install");
    std::string out;
    ASSERT_EQ(test::run_command("cmake --install " + build_dir.string() + " --prefix " + prefix, &out), 0) << out;
    ASSERT_TRUE(fs::is_regular_file(prefix + "/share/temos-viz/default-model/config.json")) << out;
    ASSERT_TRUE(fs::is_regular_file(prefix + "/share/temos-viz/MODEL_CARD.md")) << out;

    const std::string run = "cd " + prefix + " && env -u TEMOS_VIZ_DEFAULT_MODEL " + prefix + "/bin/temos-viz ";
    ASSERT_EQ(test::run_command(run + "--help", &out), 0) << out;
    EXPECT_NE(out.find("default model: " + prefix + "/share/temos-viz/default-model\n"), std::string::npos) << out;
    ASSERT_EQ(test::run_command(run + "--headless --text \"a person walks forward\" --duration 2s --export walk.npy", &out), 0)
        << out;
    EXPECT_TRUE(fs::is_regular_file(prefix + "/walk.npy")) << out;
}

// A binary far from any source tree or share/ folder (as from `cmake -B /elsewhere`) falls back to the
// tree it was configured from.
TEST(CliInstall, BinaryAnywhereFindsTheConfiguredSourceTree) {
    const std::string dir = test::make_temp_dir("anywhere");
    fs::copy_file(test::kBinary, dir + "/temos-viz");
    std::string out;
    ASSERT_EQ(test::run_command("cd " + dir + " && env -u TEMOS_VIZ_DEFAULT_MODEL " + dir + "/temos-viz --help", &out), 0) << out;
    const std::string expected = (fs::path(TEMOS_VIZ_SOURCE_DIR) / "assets" / "default-model").string();
    EXPECT_NE(out.find("default model: " + expected + "\n"), std::string::npos) << out;
}

}  // namespace
}  // namespace tv
