// Debian's Blender (3.4.1, headless) imports what temos-viz exports: the GLB and the BVH of a real
// Bandai walk and of a generated walk arrive with their joints where the NPY export has them, at
// the exported height, facing +Z on the floor, at the right speed. tests/clients/blender_check.py
// does the import (and works around 3.4.1's importer bugs); the README's Blender advice is what
// these cases show. Skipped when blender is not installed (scripts/install-deps.sh installs it).
#include <gtest/gtest.h>

#include "tests/app/client_support.h"

namespace tv {
namespace {

class ClientsBlender : public ::testing::Test {
protected:
    void SetUp() override {
        if (test::run_command("blender --version") != 0) GTEST_SKIP() << "skipped: blender not installed";
        dir = test::make_temp_dir("blender");
        motions = test::client_motions(dir);
    }
    nlohmann::json blender(const std::string& args) {
        return test::run_client("blender -b --factory-startup --python " + test::kClientScripts +
                                "/blender_check.py -- " + args);
    }
    std::string dir;
    std::vector<test::ClientMotion> motions;
};

// The import with Blender's defaults (scene at 24 fps): keys land between frames but play at the
// right speed; the rest mesh is as tall as --info says.
TEST_F(ClientsBlender, GlbWithDefaultSettings) {
    for (const test::ClientMotion& m : motions) {
        double fk = 0;
        const std::string glb = test::export_for_client(dir, m, m.name + ".glb", &fk);
        const nlohmann::json r = blender("--glb " + glb + test::npy_reference_args(dir, m));
        test::expect_faithful(r, m, fk + 1e-3);
        if (!r.is_null()) EXPECT_NEAR(r["height"]["rest_mesh_max_y_m"].get<double>(), m.info_height_m, 5e-3);
    }
}

// The README's advice: --fps-out 25 and a 25-fps scene put every key on a whole frame.
TEST_F(ClientsBlender, GlbAt25FpsInA25FpsScene) {
    for (const test::ClientMotion& m : motions) {
        double fk = 0;
        const std::string glb = test::export_for_client(dir, m, m.name + "_25.glb", &fk, "--fps-out 25");
        const nlohmann::json r = blender("--glb " + glb + " --scene-fps 25" + test::npy_reference_args(dir, m));
        test::expect_faithful(r, m, fk + 1e-3);
        if (!r.is_null()) EXPECT_TRUE(r["keys_on_whole_frames"].get<bool>());
    }
}

// --exact adds per-joint translations: Blender then reproduces the joints to float precision,
// which shows that the remaining millimetres above are the exporter's rigid bones, not the import.
TEST_F(ClientsBlender, ExactGlbToFloatPrecision) {
    for (const test::ClientMotion& m : motions) {
        double fk = 0;
        const std::string glb = test::export_for_client(dir, m, m.name + "_exact.glb", &fk, "--exact");
        test::expect_faithful(blender("--glb " + glb + test::npy_reference_args(dir, m)), m, 1e-4);
    }
}

// BVH (centimetres, imported at scale 0.01) with "Update Scene FPS/Duration" ticked.
TEST_F(ClientsBlender, BvhWithSceneRateFromTheFile) {
    for (const test::ClientMotion& m : motions) {
        double fk = 0;
        const std::string bvh = test::export_for_client(dir, m, m.name + ".bvh", &fk);
        test::expect_faithful(blender("--bvh " + bvh + " --bvh-update-scene" + test::npy_reference_args(dir, m)), m,
                              fk + 1e-3);
    }
}

}  // namespace
}  // namespace tv
