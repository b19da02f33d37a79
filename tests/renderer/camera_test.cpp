// camera_test.cpp: camera maths, framing, layout and timeline mapping, without pixels.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "motion/error.h"
#include "motion/display_transform.h"
#include "renderer/camera.h"
#include "renderer/scene.h"
#include "renderer/synthetic_motion.h"

namespace tv {
namespace {

glm::vec2 project(const Camera& c, float aspect, const glm::vec3& p) {
    const glm::vec4 clip = camera_projection_matrix(c, aspect) * camera_view_matrix(c) * glm::vec4(p, 1.0f);
    return glm::vec2(clip.x, clip.y) / clip.w;
}

TEST(Camera, ParsesPresetsAndOrbit) {
    EXPECT_EQ(parse_camera_spec("auto").mode, CameraMode::kAuto);
    EXPECT_EQ(parse_camera_spec("follow").mode, CameraMode::kFollow);
    EXPECT_EQ(parse_camera_spec("front").mode, CameraMode::kFront);
    EXPECT_EQ(parse_camera_spec("side").mode, CameraMode::kSide);
    EXPECT_EQ(parse_camera_spec("top").mode, CameraMode::kTop);
    const Camera c = parse_camera_spec("orbit:45,30,5.5");
    EXPECT_EQ(c.mode, CameraMode::kOrbit);
    EXPECT_FLOAT_EQ(c.azimuth_deg, 45.0f);
    EXPECT_FLOAT_EQ(c.elevation_deg, 30.0f);
    EXPECT_FLOAT_EQ(c.distance, 5.5f);
    EXPECT_TRUE(c.auto_target);
}

TEST(Camera, RejectsBadSpecsNamingTheFlag) {
    for (const char* bad : {"dolly", "orbit:1,2", "orbit:1,2,3,4", "orbit:a,10,3", "orbit:0,95,3", "orbit:0,10,0", "", "Front"}) {
        try {
            parse_camera_spec(bad);
            ADD_FAILURE() << "accepted '" << bad << "'";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("--camera"), std::string::npos) << e.what();
        }
    }
}

TEST(Camera, AzimuthConvention) {
    Camera c;
    c.target = glm::vec3(1, 2, 3);
    c.distance = 2.0f;
    c.elevation_deg = 0.0f;
    c.azimuth_deg = 0.0f;  // in front of a body facing +Z
    glm::vec3 e = camera_eye(c);
    EXPECT_NEAR(e.x, 1.0f, 1e-5f);
    EXPECT_NEAR(e.z, 5.0f, 1e-5f);
    c.azimuth_deg = 90.0f;  // its left side (+X in the display frame)
    e = camera_eye(c);
    EXPECT_NEAR(e.x, 3.0f, 1e-5f);
    EXPECT_NEAR(e.z, 3.0f, 1e-5f);
    c.elevation_deg = 90.0f - 1e-3f;
    EXPECT_NEAR(camera_eye(c).y, 4.0f, 1e-4f);
    // The target projects to the image centre.
    c.elevation_deg = 20.0f;
    const glm::vec2 p = project(c, 16.0f / 9.0f, c.target);
    EXPECT_NEAR(p.x, 0.0f, 1e-5f);
    EXPECT_NEAR(p.y, 0.0f, 1e-5f);
}

TEST(Camera, FramingFitsTightlyAndCentres) {
    const Motion walk = make_synthetic_walk();
    Scene scene;
    scene.motions.push_back(prepare_scene_motion(walk));
    const CameraScene cs = camera_scene(scene);
    for (float aspect : {16.0f / 9.0f, 1.0f, 0.5f})
        for (float az : {0.0f, 35.0f, 120.0f, 270.0f})
            for (float el : {5.0f, 20.0f, 60.0f}) {
                Camera c;
                c.azimuth_deg = az;
                c.elevation_deg = el;
                frame_points(c, cs.points, aspect);
                const float limit = 1.0f - 2.0f * c.frame_margin;
                float xmin = 9, xmax = -9, ymin = 9, ymax = -9;
                for (const glm::vec3& p : cs.points) {
                    const glm::vec2 q = project(c, aspect, p);
                    xmin = std::min(xmin, q.x); xmax = std::max(xmax, q.x);
                    ymin = std::min(ymin, q.y); ymax = std::max(ymax, q.y);
                }
                SCOPED_TRACE(testing::Message() << "aspect " << aspect << " az " << az << " el " << el);
                // Everything inside the margin (a little slack for the re-centring rounds)...
                EXPECT_GE(xmin, -limit - 0.02f);
                EXPECT_LE(xmax, limit + 0.02f);
                EXPECT_GE(ymin, -limit - 0.02f);
                EXPECT_LE(ymax, limit + 0.02f);
                // ...touching it on one axis (tight), and centred.
                EXPECT_GT(std::max(xmax - xmin, ymax - ymin), 2.0f * limit - 0.05f);
                EXPECT_NEAR(xmin + xmax, 0.0f, 0.03f);
                EXPECT_NEAR(ymin + ymax, 0.0f, 0.03f);
            }
}

TEST(Camera, PresetsAndFollow) {
    Scene scene;
    scene.motions.push_back(prepare_scene_motion(make_synthetic_walk()));
    scene.time = 1.0;
    const CameraScene cs = camera_scene(scene);
    const Camera front = resolve_camera(parse_camera_spec("front"), cs, 1.5f);
    EXPECT_FLOAT_EQ(front.azimuth_deg, 0.0f);
    const Camera side = resolve_camera(parse_camera_spec("side"), cs, 1.5f);
    EXPECT_FLOAT_EQ(side.azimuth_deg, 90.0f);
    const Camera top = resolve_camera(parse_camera_spec("top"), cs, 1.5f);
    EXPECT_GT(top.elevation_deg, 80.0f);
    const Camera follow = resolve_camera(parse_camera_spec("follow"), cs, 1.5f);
    const glm::vec3 root = scene.motions[0].at(scene.motions[0].frame_at(1.0), kRoot);
    EXPECT_NEAR(follow.target.x, root.x, 1e-5f);
    EXPECT_NEAR(follow.target.z, root.z, 1e-5f);
    // Following: a later time moves the target with the root.
    scene.time = 2.5;
    const Camera later = resolve_camera(parse_camera_spec("follow"), camera_scene(scene), 1.5f);
    const glm::vec3 root2 = scene.motions[0].at(scene.motions[0].frame_at(2.5), kRoot);
    EXPECT_NEAR(later.target.z, root2.z, 1e-5f);
    EXPECT_GT(glm::length(later.target - follow.target), 0.5f);
    // One adult body with its head ball fits a little beyond the default 4 m.
    EXPECT_GE(follow.distance, 4.0f);
    EXPECT_LT(follow.distance, 5.0f);
    // Several bodies far apart: following backs off until every current pose is in view.
    Scene wide = scene;
    wide.motions.push_back(scene.motions[0]);
    wide.motions.push_back(scene.motions[0]);
    wide.options.layout = SceneLayout::kRow;
    wide.options.row_gap = 3.0f;
    const CameraScene wcs = camera_scene(wide);
    const Camera wf = resolve_camera(parse_camera_spec("follow"), wcs, 1.5f);
    EXPECT_GT(wf.distance, 4.0f);
    for (const glm::vec3& q : wcs.current_points) {
        const glm::vec2 pr = project(wf, 1.5f, q);
        EXPECT_LE(std::abs(pr.x), 1.0f - 2.0f * wf.frame_margin + 1e-3f);
        EXPECT_LE(std::abs(pr.y), 1.0f - 2.0f * wf.frame_margin + 1e-3f);
    }
    // Orbit with auto target: the given angles, the target at the scene centre.
    const Camera orbit = resolve_camera(parse_camera_spec("orbit:10,20,7"), cs, 1.5f);
    EXPECT_FLOAT_EQ(orbit.distance, 7.0f);
    EXPECT_NEAR(glm::length(orbit.target - cs.bounds.center()), 0.0f, 1e-5f);
}

TEST(Camera, AutoAzimuthSeesTheFrontOfAWalk) {
    for (float heading_deg : {0.0f, 90.0f, -45.0f}) {
        SyntheticWalkParams p;
        p.turn_rate = 0.0f;
        p.heading = heading_deg * 3.14159265f / 180.0f;
        Scene scene;
        scene.motions.push_back(prepare_scene_motion(make_synthetic_walk(p)));
        // The display transform mirrors x, so a TEMOS heading h walks at display azimuth -h.
        float expected = -heading_deg + 60.0f;
        float got = scene_preferred_azimuth(scene);
        float diff = std::fmod(got - expected + 540.0f, 360.0f) - 180.0f;
        EXPECT_NEAR(diff, 0.0f, 2.0f) << "heading " << heading_deg;
    }
}

TEST(Camera, AutoAzimuthFacesABodyThatStaysInPlace) {
    for (float heading_deg : {0.0f, 90.0f, 200.0f}) {
        SyntheticWalkParams p;
        p.speed = 0.0f;  // stepping on the spot
        p.turn_rate = 0.0f;
        p.heading = heading_deg * 3.14159265f / 180.0f;
        Scene scene;
        scene.motions.push_back(prepare_scene_motion(make_synthetic_walk(p)));
        // Facing display azimuth -heading (mirror); the camera 35 degrees off the front.
        const float expected = -heading_deg + 35.0f;
        const float diff = std::fmod(scene_preferred_azimuth(scene) - expected + 720.0f + 180.0f, 360.0f) - 180.0f;
        EXPECT_NEAR(diff, 0.0f, 1.0f) << "heading " << heading_deg;
    }
}

TEST(Camera, MouseHelpers) {
    Camera c;  // kAuto
    camera_orbit(c, 10.0f, 0.0f);
    EXPECT_EQ(c.mode, CameraMode::kOrbit);
    EXPECT_FALSE(c.auto_azimuth);
    EXPECT_FLOAT_EQ(c.azimuth_deg, 35.0f - 4.0f);
    camera_orbit(c, 0.0f, 1000.0f);
    EXPECT_FLOAT_EQ(c.elevation_deg, 89.0f);  // clamped
    Camera f = parse_camera_spec("follow");
    camera_orbit(f, 5.0f, 5.0f);
    camera_zoom(f, 1.0f);
    EXPECT_EQ(f.mode, CameraMode::kFollow);  // orbit and zoom keep following
    EXPECT_NEAR(f.distance, 4.0f * 0.9f, 1e-5f);
    // Panning moves the target in the image plane: the eye-target axis keeps its direction.
    Camera p;
    p.mode = CameraMode::kOrbit;
    const glm::vec3 axis0 = glm::normalize(camera_eye(p) - p.target);
    const glm::vec3 t0 = p.target;
    camera_pan(p, 100.0f, 50.0f, 500.0f);
    EXPECT_GT(glm::length(p.target - t0), 0.01f);
    EXPECT_NEAR(glm::dot(p.target - t0, axis0), 0.0f, 1e-5f);
    camera_zoom(p, -100.0f);
    EXPECT_LE(p.distance, 500.0f);
}

TEST(Scene, DisplayTransformAppliedOnce) {
    const Motion walk = make_synthetic_walk();
    const SceneMotion m = prepare_scene_motion(walk);
    ASSERT_EQ(m.frames(), walk.frames());
    // TEMOS frame: right hip at +X; display: mirrored to -X, in metres.
    EXPECT_GT(walk.at(0, kRH).x, walk.at(0, kLH).x);
    EXPECT_LT(m.at(0, kRH).x, m.at(0, kLH).x);
    EXPECT_NEAR(m.at(0, kRoot).y, walk.at(0, kRoot).y * kDisplayScale, 1e-6f);
    EXPECT_NEAR(m.floor_y, m.bounds.min.y, 1e-6f);
    EXPECT_EQ(m.feet.size(), static_cast<size_t>(walk.frames()));
}

TEST(Scene, RowLayoutSpacesPathsApart) {
    Scene scene;
    for (int i = 0; i < 3; ++i) {
        SyntheticWalkParams p;
        p.turn_rate = 0.15f * (i - 1);  // all mostly along +Z: lanes along X
        scene.motions.push_back(prepare_scene_motion(make_synthetic_walk(p)));
    }
    scene.options.layout = SceneLayout::kOverlay;
    for (const glm::vec3& o : layout_offsets(scene)) EXPECT_EQ(o, glm::vec3(0.0f));
    scene.options.layout = SceneLayout::kRow;
    scene.options.row_gap = 0.5f;
    std::vector<glm::vec3> offsets = layout_offsets(scene);
    for (size_t i = 0; i + 1 < offsets.size(); ++i) {
        const float right_edge = scene.motions[i].bounds.max.x + offsets[i].x;
        const float left_edge = scene.motions[i + 1].bounds.min.x + offsets[i + 1].x;
        EXPECT_NEAR(left_edge - right_edge, 0.5f, 1e-4f);
        EXPECT_EQ(offsets[i].y, 0.0f);
        EXPECT_EQ(offsets[i].z, 0.0f);
    }
    const Bounds all = scene_bounds(scene);
    EXPECT_NEAR(all.min.x + all.max.x, 0.0f, 1e-4f);  // centred on x = 0
    // An invisible motion takes no slot.
    scene.motions[1].visible = false;
    offsets = layout_offsets(scene);
    EXPECT_NEAR(scene.motions[2].bounds.min.x + offsets[2].x - (scene.motions[0].bounds.max.x + offsets[0].x), 0.5f, 1e-4f);
}

TEST(Scene, RowLanesAcrossTheDirectionOfTravel) {
    // Walking along X (TEMOS heading 90 degrees): lanes go along Z, X stays.
    Scene scene;
    for (int i = 0; i < 2; ++i) {
        SyntheticWalkParams p;
        p.turn_rate = 0.0f;
        p.heading = 1.5708f;
        p.phase = i;
        scene.motions.push_back(prepare_scene_motion(make_synthetic_walk(p)));
    }
    scene.options.layout = SceneLayout::kRow;
    const std::vector<glm::vec3> offsets = layout_offsets(scene);
    EXPECT_EQ(offsets[0].x, 0.0f);
    EXPECT_EQ(offsets[1].x, 0.0f);
    EXPECT_NEAR(scene.motions[1].bounds.min.z + offsets[1].z - (scene.motions[0].bounds.max.z + offsets[0].z),
                scene.options.row_gap, 1e-4f);
}

TEST(Scene, TimelineAndSequenceFrames) {
    Scene scene;
    SyntheticWalkParams p;
    p.frames = 1000;
    scene.motions.push_back(prepare_scene_motion(make_synthetic_walk(p)));
    const SceneMotion& m = scene.motions[0];
    for (int f = 0; f < 1000; ++f) ASSERT_EQ(m.frame_at(f / static_cast<double>(m.fps)), f);
    EXPECT_EQ(m.frame_at(-1.0), 0);
    EXPECT_EQ(m.frame_at(1e6), 999);
    EXPECT_NEAR(scene_duration(scene), 999 / 12.5, 1e-9);
    const std::vector<int> seq = sequence_frames(40, 6);
    ASSERT_EQ(seq.size(), 6u);
    EXPECT_EQ(seq.front(), 0);
    EXPECT_EQ(seq.back(), 39);
    for (size_t i = 1; i < seq.size(); ++i) EXPECT_GT(seq[i], seq[i - 1]);
    EXPECT_EQ(sequence_frames(1, 5), std::vector<int>{0});
}

TEST(Scene, SequenceFilmStripForMotionsInPlace) {
    Scene scene;
    SyntheticWalkParams p;
    p.speed = 0.0f;
    p.turn_rate = 0.0f;
    scene.motions.push_back(prepare_scene_motion(make_synthetic_walk(p)));
    scene.options.sequence = 5;
    // In place: successive poses 0.55 m apart towards the body's left (+X in the display frame
    // for a body facing +Z).
    for (int k = 0; k < 5; ++k) {
        const glm::vec3 o = sequence_pose_offset(scene, 0, k);
        EXPECT_NEAR(o.x, 0.55f * k, 1e-4f);
        EXPECT_NEAR(o.z, 0.0f, 1e-4f);
    }
    // Framing covers the spread poses.
    const CameraScene cs = camera_scene(scene);
    EXPECT_EQ(cs.points.size(), 5u * (kNumJoints + 1));  // the joints and the head top of each pose
    EXPECT_GT(cs.bounds.size().x, 4 * 0.55f);
    scene.options.sequence_spacing = 0.0f;
    EXPECT_EQ(sequence_pose_offset(scene, 0, 3), glm::vec3(0.0f));
    // A walk moves by itself: no spreading.
    Scene walk;
    walk.motions.push_back(prepare_scene_motion(make_synthetic_walk()));
    walk.options.sequence = 5;
    EXPECT_EQ(sequence_pose_offset(walk, 0, 4), glm::vec3(0.0f));
    // No sequence: nothing moves.
    scene.options.sequence = 0;
    scene.options.sequence_spacing = -1.0f;
    EXPECT_EQ(sequence_pose_offset(scene, 0, 2), glm::vec3(0.0f));
}

TEST(Scene, TintsAndLayoutParsing) {
    Scene scene;
    scene.motions.push_back(prepare_scene_motion(make_synthetic_walk()));
    assign_default_tints(scene);
    EXPECT_EQ(scene.motions[0].tint_strength, 0.0f);  // one motion: the paper's colours
    scene.motions.push_back(scene.motions[0]);
    assign_default_tints(scene);
    EXPECT_GT(scene.motions[0].tint_strength, 0.0f);
    EXPECT_NE(scene.motions[0].tint, scene.motions[1].tint);
    EXPECT_EQ(parse_scene_layout("row"), SceneLayout::kRow);
    EXPECT_THROW(parse_scene_layout("grid"), InputError);
    EXPECT_THROW(prepare_scene_motion(make_motion(0, 12.5f)), InputError);
}

}  // namespace
}  // namespace tv
