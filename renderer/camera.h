// camera.h: the viewer's camera: auto-framing, follow-the-root, free orbit and fixed presets, plus
// the mouse helpers (orbit, pan, zoom) the window uses.
//
// Used by the SceneRenderer (view and projection), the headless CLI (--camera) and the GUI. Pure
// maths, no GL: everything here is tested without pixels (tests/renderer/camera_test.cpp).
//
// Conventions: the DISPLAY frame (metres, Y up, right-handed; the TEMOS mirror already undone, see
// motion/display_transform.h). Azimuth is measured around +Y from +Z towards +X: azimuth 0 puts the
// eye on the +Z axis looking towards -Z, i.e. in front of a body in its canonical orientation
// (which faces +Z); azimuth 90 looks at its left side. Elevation is above the horizon.
#pragma once

#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace tv {

enum class CameraMode {
    kAuto,    // frames the whole motion(s), all frames, from a 3/4 view; azimuth/elevation kept
    kFollow,  // looks at the root of the current frame; azimuth/elevation/distance kept
    kOrbit,   // free: azimuth, elevation, distance and target are exactly what is stored
    kFront,   // preset azimuth 0, elevation 10, framed like kAuto
    kSide,    // preset azimuth 90, elevation 10, framed like kAuto
    kTop,     // preset elevation 89 (straight down would make "up" degenerate), framed like kAuto
};

// Axis-aligned box in the display frame. Empty until something is added.
struct Bounds {
    glm::vec3 min{1e30f};
    glm::vec3 max{-1e30f};
    bool empty() const { return min.x > max.x; }
    void add(const glm::vec3& p);
    void add(const Bounds& b);
    glm::vec3 center() const { return (min + max) * 0.5f; }
    glm::vec3 size() const { return empty() ? glm::vec3(0.0f) : max - min; }
};

struct Camera {
    CameraMode mode = CameraMode::kAuto;
    float azimuth_deg = 35.0f;    // the paper-like 3/4 view by default
    float elevation_deg = 18.0f;
    float distance = 4.0f;        // metres from eye to target
    glm::vec3 target{0.0f, 0.9f, 0.0f};
    // kOrbit only: place the target at the centre of the scene on each resolve (what
    // --camera orbit:AZ,EL,DIST asks for); panning clears it.
    bool auto_target = false;
    // kAuto only: choose the azimuth from the scene (preferred_azimuth_deg of resolve_camera: a
    // 3/4 view across the direction of travel, so a walk spreads over the image as in the paper's
    // figures); false keeps azimuth_deg. Orbiting with the mouse clears it.
    bool auto_azimuth = true;
    float fov_y_deg = 35.0f;
    // Margin kept around framed bounds, as a fraction of the image (0.08 = 8 % on each side).
    float frame_margin = 0.08f;
};

// Parses --camera: "auto", "follow", "front", "side", "top" or "orbit:AZ,EL,DIST" (degrees,
// degrees, metres; the target is then placed by auto-framing). Throws InputError naming --camera.
Camera parse_camera_spec(const std::string& spec);
const char* camera_mode_name(CameraMode mode);

// Eye position implied by target, azimuth, elevation and distance.
glm::vec3 camera_eye(const Camera& camera);
// Right-handed look-at with +Y up.
glm::mat4 camera_view_matrix(const Camera& camera);
// Perspective projection for an image of the given aspect (width / height). Near and far planes
// follow the distance so depth precision stays good at any zoom.
glm::mat4 camera_projection_matrix(const Camera& camera, float aspect);

// Sets target and distance so that every point fits the image (aspect = width / height) seen from
// the camera's azimuth and elevation, with camera.frame_margin around it, centred. Fitting the
// points themselves (not their bounding box) keeps a diagonal walk from leaving empty floor.
void frame_points(Camera& camera, const std::vector<glm::vec3>& points, float aspect);
// The same for the 8 corners of a box.
void frame_bounds(Camera& camera, const Bounds& bounds, float aspect);

// What the automatic modes need to know about the scene (scene.h: camera_scene()).
struct CameraScene {
    std::vector<glm::vec3> points;      // every visible joint of every frame (what framing fits)
    Bounds bounds;                      // their box
    glm::vec3 current_root{0.0f};       // centroid of the visible roots now (what kFollow tracks)
    std::vector<glm::vec3> current_points;  // every visible joint now (what kFollow keeps in view)
    float floor_y = 0.0f;               // the ground height
    float preferred_azimuth_deg = 35.0f;  // kAuto with auto_azimuth
};

// Resolves a camera in one of the automatic modes for the current scene, once per frame:
//   kAuto: azimuth from the scene when auto_azimuth, then frame_points(points).
//   kFront / kSide / kTop: preset azimuth/elevation, then frame_points(points).
//   kFollow: target = current root (at a fixed height above the floor); azimuth and elevation
//            unchanged; the distance is camera.distance (<= 0: 4 m), or more when the current
//            poses (several motions) would not fit otherwise.
//   kOrbit: unchanged, except the target at the centre of the bounds when auto_target.
Camera resolve_camera(const Camera& camera, const CameraScene& scene, float aspect);

// Mouse helpers for the window. Each switches an automatic mode to kOrbit where needed, so the
// view does not jump back on the next frame (kFollow keeps following under orbit and zoom).
// dx, dy: cursor motion in pixels; viewport_height: pixels.
void camera_orbit(Camera& camera, float dx_pixels, float dy_pixels);
void camera_pan(Camera& camera, float dx_pixels, float dy_pixels, float viewport_height);
// steps > 0 zooms in (mouse wheel up), each step by 10 %.
void camera_zoom(Camera& camera, float steps);

}  // namespace tv
