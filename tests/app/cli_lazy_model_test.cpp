// The program opens the model layer (libtemos-viz-model.so, and with it LibTorch) only for
// commands that run the network: importing, inspecting, rendering and exporting motion files
// never map LibTorch. Checked with the dynamic loader's own report (LD_DEBUG=libs lists every
// library a process loads, dlopen included).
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

    for (const std::string& args : {"--headless --motion " + walk + " --info",
                                    "--headless --motion " + walk + " --render " + dir + "/walk.png",
                                    "--headless --motion " + walk + " --export " + dir + "/walk.glb",
                                    "--headless --motion " + walk + " --export " + dir + "/walk.bvh", std::string("--help")}) {
        SCOPED_TRACE(args);
        EXPECT_FALSE(loads_libtorch(args, &log)) << log.substr(0, 2000);
        EXPECT_EQ(log.find("libtemos-viz-model.so"), std::string::npos);
    }
}

}  // namespace
}  // namespace tv
