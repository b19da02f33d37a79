// client_support.h: what the real-client tests share (clients_blender_test.cpp,
// clients_three_test.cpp): the motions they export, one run of a client check script from
// tests/clients/, and the checks every client must pass.
//
// The scripts load an export the way a user would (Blender 3.4.1 headless; three.js's GLTFLoader
// and AnimationMixer under Node), sample the 21 joints at several times, compare them with the NPY
// export of the same motion after one rigid fit (no scale), and print one "CLIENT_RESULT {json}".
#pragma once

#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "motion/display_transform.h"
#include "tests/app/cli_support.h"
#include "tests/test_support.h"

namespace tv::test {

inline const std::string kClientScripts = std::string(TEMOS_VIZ_SOURCE_DIR) + "/tests/clients";

// A motion a user would export: its name, the file the exports come from (or a prompt), and the
// height `--info` prints for it.
struct ClientMotion {
    std::string name;
    std::string source_args;  // "--motion FILE" or "--text ... --seed 0"
    double info_height_m = 0.0;
};

// The real Bandai walk when the data is there, and always a walk of the default model.
inline std::vector<ClientMotion> client_motions(const std::string& dir) {
    std::vector<ClientMotion> motions;
    const std::string bandai = bandai_data_dir(1);
    if (!bandai.empty())
        motions.push_back({"bandai_walk", "--motion " + bandai + "/dataset-1_walk_normal_001.bvh", 0.0});
    else
        std::printf("note: Bandai Namco data not found; only the generated motion is checked\n");
    motions.push_back({"generated_walk", "--text \"a person walks forward\" --seed 0", 0.0});
    for (ClientMotion& m : motions) {
        std::string out;
        EXPECT_EQ(run_headless(m.source_args + " --export " + dir + "/" + m.name + ".npy", &out), 0) << out;
        EXPECT_EQ(run_headless("--motion " + dir + "/" + m.name + ".npy --info", &out), 0) << out;
        std::smatch match;
        if (std::regex_search(out, match, std::regex(R"(height:\s+([0-9.]+) m)"))) m.info_height_m = std::stod(match[1]);
        EXPECT_GT(m.info_height_m, 1.5) << out;
    }
    return motions;
}

// Exports `m` as dir/NAME.EXT with extra export options; returns the path. The exporter prints the
// largest forward-kinematics error of what it wrote ("FK error ... max X cm": rigid bones cannot
// follow a body whose bone lengths vary); `fk_max_m` receives it in metres, the bound a faithful
// client must reproduce the joints within.
inline std::string export_for_client(const std::string& dir, const ClientMotion& m, const std::string& file,
                                     double* fk_max_m, const std::string& options = "") {
    const std::string path = dir + "/" + file;
    std::string out;
    EXPECT_EQ(run_headless(m.source_args + " " + options + " --export " + path, &out), 0) << out;
    std::smatch match;
    *fk_max_m = 1.0;  // no figure printed: nothing to compare against, every check fails
    if (std::regex_search(out, match, std::regex(R"(FK error[^\n]*max ([0-9.]+) cm)"))) *fk_max_m = std::stod(match[1]) / 100.0;
    EXPECT_LT(*fk_max_m, 0.2) << out;
    return path;
}

// Runs a client command line; returns its CLIENT_RESULT (null on failure, with the output reported).
inline nlohmann::json run_client(const std::string& command) {
    std::string out;
    const int rc = run_command(command, &out);
    EXPECT_EQ(rc, 0) << command << "\n" << out;
    const size_t at = out.find("CLIENT_RESULT ");
    if (rc != 0 || at == std::string::npos) {
        ADD_FAILURE() << "no CLIENT_RESULT from: " << command << "\n" << out;
        return nullptr;
    }
    const size_t end = out.find('\n', at);
    std::printf("%s\n", out.substr(at, end - at).c_str());
    return nlohmann::json::parse(out.substr(at + 14, end == std::string::npos ? std::string::npos : end - at - 14));
}

// "--npy F --units-per-metre U" for the motion's NPY export.
inline std::string npy_reference_args(const std::string& dir, const ClientMotion& m) {
    return " --npy " + dir + "/" + m.name + ".npy --units-per-metre " + std::to_string(1.0 / kDisplayScale);
}

// What every client must show of an export. `max_error_m`: the joints after the rigid fit, both at
// the file's own key times and where the client plays them (so the frame rate is right too); the
// exporter's own FK error plus 1 mm is what a faithful client achieves.
inline void expect_faithful(const nlohmann::json& r, const ClientMotion& m, double max_error_m) {
    if (r.is_null()) return;
    SCOPED_TRACE(m.name + " in " + r.value("client", std::string("?")) + ": " + r.value("file", std::string("?")));
    EXPECT_LT(r["pose_error"]["max_m"].get<double>(), max_error_m);
    EXPECT_LT(r["playback_error"]["max_m"].get<double>(), max_error_m);
    EXPECT_NEAR(r["duration_played_s"].get<double>(), r["npy_duration_s"].get<double>(), 1e-3);
    EXPECT_NEAR(r["floor_m"].get<double>(), 0.0, 3e-3);        // the lowest joint on the floor
    EXPECT_NEAR(r["facing_yaw_deg"].get<double>(), 0.0, 1.0);   // facing +Z at the first frame
}

}  // namespace tv::test
