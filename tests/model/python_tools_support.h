// python_tools_support.h: what the tests of the Python tools (tools/*.py) share: Debian's Python
// with python3-torch, the tools/ folder, the real BERT vocab.txt, and a skip when torch is missing.
// Used by converter_test.cpp and converter_official_test.cpp; the rest of the suite needs no Python.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace tv::test {

// Debian's interpreter: the `python3` on PATH is another one, without torch.
inline const std::string kPython = "/usr/bin/python3";
inline const std::string kTools = std::string(TEMOS_VIZ_SOURCE_DIR) + "/tools";

// Whether kPython can import torch (asked once per test executable).
inline bool have_torch() {
    static const int rc = run_command(kPython + " -c 'import torch'");
    return rc == 0;
}

// The real DistilBERT vocab.txt under TEMOS_VIZ_DATA, or "" when the data is not available.
inline std::string vocab_path() {
    const std::string data = shared_data_dir();
    return data.empty() ? "" : data + "/fixtures/bert/vocab.txt";
}

}  // namespace tv::test

// Skips the current test, with a message saying what to install, when kPython has no torch.
#define REQUIRE_TORCH()                                                                                  \
    do {                                                                                                 \
        if (!tv::test::have_torch())                                                                     \
            GTEST_SKIP() << "skipped: " << tv::test::kPython << " with python3-torch not available " \
                         << "(apt-get install python3-torch)";                                           \
    } while (0)
