// three.js (pinned in tests/clients/package.json) loads the GLB with GLTFLoader and plays it with
// AnimationMixer: the joints of a real Bandai walk and of a generated walk are where the NPY export
// has them, at the exported height, facing +Z on the floor, at the right speed.
// tests/clients/three_check.mjs does the loading. Skipped when three is not installed
// (scripts/test.sh runs npm ci in tests/clients).
#include <filesystem>

#include <gtest/gtest.h>

#include "tests/app/client_support.h"

namespace tv {
namespace {

class ClientsThree : public ::testing::Test {
protected:
    void SetUp() override {
        if (!std::filesystem::exists(test::kClientScripts + "/node_modules/three") || test::run_command("node --version") != 0)
            GTEST_SKIP() << "skipped: three.js not installed (run: cd tests/clients && npm ci)";
        dir = test::make_temp_dir("three");
        motions = test::client_motions(dir);
    }
    nlohmann::json three(const std::string& args) {
        return test::run_client("node " + test::kClientScripts + "/three_check.mjs " + args);
    }
    std::string dir;
    std::vector<test::ClientMotion> motions;
};

TEST_F(ClientsThree, GlbPlaysWithAnimationMixer) {
    for (const test::ClientMotion& m : motions) {
        double fk = 0;
        const std::string glb = test::export_for_client(dir, m, m.name + ".glb", &fk);
        const nlohmann::json r = three("--glb " + glb + test::npy_reference_args(dir, m));
        test::expect_faithful(r, m, fk + 1e-3);
        if (!r.is_null()) EXPECT_NEAR(r["height"]["rest_mesh_max_y_m"].get<double>(), m.info_height_m, 5e-3);
    }
}

TEST_F(ClientsThree, ExactGlbToFloatPrecision) {
    for (const test::ClientMotion& m : motions) {
        double fk = 0;
        const std::string glb = test::export_for_client(dir, m, m.name + "_exact.glb", &fk, "--exact");
        test::expect_faithful(three("--glb " + glb + test::npy_reference_args(dir, m)), m, 1e-4);
    }
}

}  // namespace
}  // namespace tv
