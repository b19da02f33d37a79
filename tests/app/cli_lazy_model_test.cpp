// The program opens the model layer (libtemos-viz-model.so, and with it LibTorch) only for
// commands that run the network, and the training layer (libtemos-viz-train.so) only for train and
// eval: importing, inspecting, rendering and exporting motion files never map LibTorch, and
// generation and the window never load the trainer. Checked with the dynamic loader's own report
// (LD_DEBUG=libs lists every library a process loads, dlopen included).
#include <gtest/gtest.h>

#include "tests/app/cli_support.h"

namespace tv {
namespace {

// Whether the loader was asked for LibTorch while temos-viz ran `args`.
bool loads_libtorch(const std::string& args, std::string* log) {
    const int rc = test::run_command("LD_DEBUG=libs " + test::kBinary + " " + args + " 2>&1", log);
    EXPECT_EQ(rc, 0) << *log;
    return log->find("libtorch_cpu.so") != std::string::npos;
}

TEST(CliLazyModel, FileCommandsDoNotLoadLibTorch) {
    const std::string dir = test::make_temp_dir("cli_lazy_model");
    const std::string walk = dir + "/walk.npy";
    std::string log;
    // Generating needs the network: the positive case, which also makes the file.
    EXPECT_TRUE(loads_libtorch("--headless --text \"a person walks forward\" --export " + walk, &log))
        << "the loader's report names no libtorch_cpu.so, so this test could not see it:\n" << log.substr(0, 2000);
    EXPECT_NE(log.find("libtemos-viz-model.so"), std::string::npos);
    EXPECT_EQ(log.find("libtemos-viz-train.so"), std::string::npos) << "generation loaded the trainer";

    for (const std::string& args : {"--headless --motion " + walk + " --info",
                                    "--headless --motion " + walk + " --render " + dir + "/walk.png",
                                    "--headless --motion " + walk + " --export " + dir + "/walk.glb",
                                    "--headless --motion " + walk + " --export " + dir + "/walk.bvh", std::string("--help")}) {
        SCOPED_TRACE(args);
        EXPECT_FALSE(loads_libtorch(args, &log)) << log.substr(0, 2000);
        EXPECT_EQ(log.find("libtemos-viz-model.so"), std::string::npos);
    }
    EXPECT_TRUE(loads_libtorch("train --help", &log));
    EXPECT_NE(log.find("libtemos-viz-train.so"), std::string::npos) << log.substr(0, 2000);
}

TEST(CliLazyModel, TheWindowDoesNotLoadTheTrainer) {
    if (test::run_command("command -v xvfb-run >/dev/null") != 0) GTEST_SKIP() << "skipped: xvfb-run not installed";
    const std::string dir = test::make_temp_dir("cli_lazy_window");
    test::run_command("printf 'size 320 240\\nwait 60\\nquit\\n' > " + dir + "/s.script");
    std::string log;
    const int rc = test::run_command("XDG_CONFIG_HOME=" + dir + " LD_DEBUG=libs xvfb-run -a " + test::kBinary +
                                         " --gui-script " + dir + "/s.script 2>&1",
                                     &log);
    if (rc == 2 && log.find("this build has no window") != std::string::npos) GTEST_SKIP() << "skipped: built without the window";
    ASSERT_EQ(rc, 0) << log.substr(log.size() > 3000 ? log.size() - 3000 : 0);
    EXPECT_NE(log.find("libtemos-viz-model.so"), std::string::npos) << "the window runs in the model library";
    EXPECT_EQ(log.find("libtemos-viz-train.so"), std::string::npos) << "the window loaded the trainer";
}

}  // namespace
}  // namespace tv
