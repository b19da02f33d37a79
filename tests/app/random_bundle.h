// random_bundle.h: the model the app tests use when the default model is absent: a random bundle of
// the official architecture (DistilBERT text encoder), made once per machine (about 30 s) by the
// project's Python reference (tools/temos_reference.py) and converted as a downloaded release would
// be (tools/convert_temos_checkpoint.py). Needs /usr/bin/python3 with torch and the DistilBERT
// vocab.txt of ../shared/data; otherwise "" and `why_not` says what is missing.
#pragma once

#include <filesystem>
#include <string>

#include "tests/test_support.h"

namespace tv::test {

inline std::string shipped_default_model() {
    const std::string dir = std::string(TEMOS_VIZ_SOURCE_DIR) + "/assets/default-model";
    return std::filesystem::exists(dir + "/config.json") ? dir : "";
}

inline std::string official_random_bundle(std::string* why_not) {
    namespace fs = std::filesystem;
    const fs::path root = fs::temp_directory_path() / "temos-viz-test-random-model";
    const fs::path bundle = root / "bundle";
    if (fs::exists(bundle / "config.json")) return bundle.string();
    if (run_command("/usr/bin/python3 -c 'import torch' >/dev/null") != 0) {
        *why_not = "/usr/bin/python3 has no torch to make a random model";
        return "";
    }
    const std::string src = TEMOS_VIZ_SOURCE_DIR;
    const std::string vocab = (shared_data_dir().empty() ? src + "/../shared/data" : shared_data_dir()) +
                              "/fixtures/bert/vocab.txt";
    if (!fs::exists(vocab)) {
        *why_not = "no DistilBERT vocab.txt to make a random model (" + vocab + ")";
        return "";
    }
    fs::remove_all(root);
    fs::create_directories(root);
    const std::string rel = (root / "release").string();
    // temos_reference.py seeds torch only after building the model, so parameters created in
    // constructors (e.g. the mu/logvar tokens) would differ per run; seeding first makes the
    // bundle, and with it the window's golden, the same on every machine.
    const std::string cmd = "/usr/bin/python3 -c \"import runpy, sys, torch; torch.manual_seed(1234); "
                            "sys.argv = ['temos_reference.py', 'checkpoint', '--out', '" + rel + "', '--seed', '1234']; "
                            "runpy.run_path('" + src + "/tools/temos_reference.py', run_name='__main__')\" && " +
                            "/usr/bin/python3 " + src + "/tools/convert_temos_checkpoint.py --run " + rel +
                            "/pretrained_models/kit-mmm-xyz/3l49g7hv --stats " + rel +
                            "/deps/transforms/joints2jfeats/rifke/kit-mmm-xyz --vocab " + vocab + " --out " +
                            (root / "bundle.tmp").string();
    std::string out;
    if (run_command(cmd, &out) != 0) {
        *why_not = "could not make a random model: " + out;
        return "";
    }
    fs::remove_all(rel);  // the fake release is only an input of the converter
    fs::rename(root / "bundle.tmp", bundle);
    return bundle.string();
}

}  // namespace tv::test
