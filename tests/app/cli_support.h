// cli_support.h: what the end-to-end tests of the command line share (cli_export_test.cpp,
// cli_export_bad_test.cpp, cli_info_test.cpp): the built temos-viz binary, one headless run of it,
// and a motion written as the official sampling scripts write it.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "motion/motion.h"
#include "motion/npy.h"
#include "motion/resample.h"
#include "tests/test_support.h"

namespace tv::test {

// build/bin/temos-viz (a compile definition of every test executable).
inline const std::string kBinary = TEMOS_VIZ_BINARY;

// Runs `temos-viz --headless ARGS`; returns the exit code, stdout+stderr go to `output` when given.
inline int run_headless(const std::string& args, std::string* output = nullptr) {
    return run_command(kBinary + " --headless " + args, output);
}

// Runs `temos-viz ARGS` with a time limit, so that a hang fails the test instead of blocking it.
inline int run_cli_within(int seconds, const std::string& args, std::string* output) {
    return run_command("timeout " + std::to_string(seconds) + " " + kBinary + " " + args, output);
}

// Names in `dir` (hidden ones too), sorted, one per line: what a command left behind.
inline std::string listing(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    std::string out;
    for (const std::string& n : names) out += n + "\n";
    return out;
}

// Writes dir/name as the official sampling scripts write a motion: [T,21,3] float64 at 100 fps
// (m upsampled 8x from 12.5 fps); returns the path.
inline std::string write_official_clip(const std::string& dir, const std::string& name, const Motion& m) {
    const std::string path = dir + "/" + name;
    write_npy_file(path, motion_to_npy(upsample_linear(m, 8)), NpyDtype::kFloat64);
    return path;
}

}  // namespace tv::test
