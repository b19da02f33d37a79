// golden_test.cpp: the renderer's pixels against committed goldens (320x180, OSMesa/llvmpipe),
// and proof that the comparison catches a changed colour or camera parameter.
//
// Scenes use the synthetic walker (renderer/synthetic_motion.h) so the suite needs no data.
// Images are made exactly as `temos-viz --render` makes them (HeadlessRenderer, default
// supersampling), so the goldens cover the CLI's path.
#include <memory>

#include <gtest/gtest.h>

#include "renderer/headless_renderer.h"
#include "renderer/synthetic_motion.h"
#include "tests/renderer/golden.h"

namespace tv {
namespace {

constexpr int kWidth = 320, kHeight = 180;

HeadlessRenderer& renderer() {
    static std::unique_ptr<HeadlessRenderer> r = std::make_unique<HeadlessRenderer>();
    return *r;
}

Image render(const Scene& scene, const Camera& camera) {
    return renderer().render(scene, camera, kWidth, kHeight, default_supersample(kWidth, kHeight));
}

Scene one_walker(double frame) {
    Scene scene;
    scene.motions.push_back(prepare_scene_motion(make_synthetic_walk()));
    assign_default_tints(scene);
    scene.options.labels = false;  // as the CLI does for a single file
    scene.time = frame / kTemosFps;
    return scene;
}

Scene two_in_a_row() {
    Scene scene;
    SyntheticWalkParams a, b;
    b.turn_rate = -0.4f;
    b.phase = 1.5f;
    b.speed = 700.0f;
    Motion ma = make_synthetic_walk(a), mb = make_synthetic_walk(b);
    ma.label = "walk A";
    mb.label = "walk B";
    scene.motions.push_back(prepare_scene_motion(ma));
    scene.motions.push_back(prepare_scene_motion(mb));
    assign_default_tints(scene);
    scene.options.layout = SceneLayout::kRow;
    scene.time = 20 / kTemosFps;
    return scene;
}

TEST(RendererGolden, OneClipOneFrame) {
    test::expect_matches_golden("one_clip_frame20", render(one_walker(20), parse_camera_spec("auto")), renderer().renderer_string());
}

TEST(RendererGolden, SequenceStill) {
    Scene scene = one_walker(0);
    scene.options.sequence = 6;
    test::expect_matches_golden("sequence6", render(scene, parse_camera_spec("auto")), renderer().renderer_string());
}

TEST(RendererGolden, TwoMotionsInARow) {
    test::expect_matches_golden("two_in_a_row", render(two_in_a_row(), parse_camera_spec("auto")), renderer().renderer_string());
}

TEST(RendererGolden, FollowCamera) {
    test::expect_matches_golden("follow_frame30", render(one_walker(30), parse_camera_spec("follow")), renderer().renderer_string());
}

TEST(RendererGolden, SidePresetWithoutGridOrTrajectory) {
    Scene scene = one_walker(12);
    scene.options.grid = false;
    scene.options.trajectory = false;
    test::expect_matches_golden("side_plain_frame12", render(scene, parse_camera_spec("side")), renderer().renderer_string());
}

// The goldens must see a change of a chain colour, and of a camera parameter: render the golden
// scene perturbed and require the comparison to FAIL.
TEST(RendererGolden, DetectsChangedColour) {
    if (test::update_goldens()) GTEST_SKIP() << "updating goldens";
    Image golden;
    std::string golden_renderer;
    ASSERT_TRUE(test::load_golden("one_clip_frame20", golden, golden_renderer));
    Scene scene = one_walker(20);
    scene.options.style.chain_colors[kLeftLeg] = glm::vec3(0.10f, 0.36f, 0.78f);  // blue, slightly shifted
    const test::ImageDiff d = test::compare_to_golden(render(scene, parse_camera_spec("auto")), golden);
    EXPECT_FALSE(test::passes_golden(d)) << "a changed left-leg colour went unnoticed (" << d.failing << " pixels differ)";
}

TEST(RendererGolden, DetectsChangedCamera) {
    if (test::update_goldens()) GTEST_SKIP() << "updating goldens";
    Image golden;
    std::string golden_renderer;
    ASSERT_TRUE(test::load_golden("one_clip_frame20", golden, golden_renderer));
    Camera camera = parse_camera_spec("auto");
    camera.elevation_deg += 2.0f;  // (kAuto picks the azimuth from the scene; the elevation is kept)
    const test::ImageDiff d = test::compare_to_golden(render(one_walker(20), camera), golden);
    EXPECT_FALSE(test::passes_golden(d)) << "a 2-degree elevation change went unnoticed (" << d.failing << " pixels differ)";
}

TEST(RendererGolden, Deterministic) {
    const Image a = render(two_in_a_row(), parse_camera_spec("auto"));
    const Image b = render(two_in_a_row(), parse_camera_spec("auto"));
    EXPECT_EQ(a.rgb, b.rgb);
}

TEST(RendererGolden, RendererStringIsRecorded) {
    EXPECT_FALSE(renderer().renderer_string().empty());
    std::cout << "GL renderer: " << renderer().renderer_string() << "\n";
}

}  // namespace
}  // namespace tv
