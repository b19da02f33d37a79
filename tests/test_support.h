// test_support.h: where the tests find real data and the built binary.
//
// Real data lives outside the repository, in ../shared/data. Tests find it through
// TEMOS_VIZ_DATA (the shared/data folder) and TEMOS_VIZ_UNPACKED (where scripts/prepare-data.sh
// unpacked the Bandai Namco archives); when they are unset, the tests that need them skip with
// a message saying so, and a fresh clone still passes.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace tv::test {

// $TEMOS_VIZ_DATA, or "" when unset or missing.
std::string shared_data_dir();
// The `data/` folder of the unpacked Bandai Namco dataset N (1 or 2), or "" when unavailable.
std::string bandai_data_dir(int n);
// All .bvh files in a folder, sorted.
std::vector<std::string> list_files(const std::string& dir, const std::string& extension);
// A fresh empty directory under the test's temporary folder.
std::string make_temp_dir(const std::string& name);
// Runs a shell command, returns its exit code; stdout+stderr go to `output` when given.
int run_command(const std::string& command, std::string* output = nullptr);
// The message of the InputError that `f` throws, or "" when it throws none.
std::string input_error_of(const std::function<void()>& f);

}  // namespace tv::test

// Skip the current test with a clear message when a data path is empty.
#define TV_REQUIRE_DATA(path, what)                                                        \
    do {                                                                                   \
        if ((path).empty())                                                                \
            GTEST_SKIP() << "skipped: " << (what)                                          \
                         << " not found (set TEMOS_VIZ_DATA / TEMOS_VIZ_UNPACKED, as .ci/run does)"; \
    } while (0)
