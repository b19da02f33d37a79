// scene.h: what the SceneRenderer draws: prepared motions (in the display frame) with their
// presentation (tint, label, visibility), the current time, the layout and the display toggles.
//
// Built by the headless CLI (app/render_cli.cpp) and the GUI (app/gui/) alike; pure C++ without GL,
// so layout and framing are tested without pixels (tests/renderer/camera_test.cpp).
//
// A Motion is in the TEMOS frame (mirror image, MMM millimetre units). prepare_scene_motion applies
// the display transform (motion/display_transform.h) ONCE, here; everything downstream (layout,
// camera, drawing) works in the display frame: metres, Y up, right-handed.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "motion/foot_contact.h"
#include "motion/motion.h"
#include "renderer/camera.h"

namespace tv {

enum class SceneLayout {
    kOverlay,  // every motion where it is
    kRow,      // side by side in lanes (along X, or along Z when the motions travel along X),
               // spaced automatically so their whole paths never overlap
};

// Parses --layout ("overlay" | "row"); throws InputError naming --layout.
SceneLayout parse_scene_layout(const std::string& text);

// One motion, ready to draw.
struct SceneMotion {
    // Filled by prepare_scene_motion:
    std::vector<glm::vec3> joints;                 // frames x 21, display frame (metres)
    std::vector<std::array<FootState, 4>> feet;    // per frame, for tv::kFootJoints (heels, toes)
    float fps = kTemosFps;
    Bounds bounds;                                 // every joint of every frame
    float floor_y = 0.0f;                          // lowest foot joint over the motion

    // Presentation, set by the caller (the CLI, the GUI):
    std::string label;        // drawn above the body when SceneOptions::labels; "" draws none
    glm::vec3 tint{0.0f};     // per-motion colour; mixed into the chain colours by tint_strength
    float tint_strength = 0.0f;  // 0: the paper's chain colours as they are; 1: the tint only
    bool visible = true;

    int frames() const { return static_cast<int>(joints.size() / kNumJoints); }
    const glm::vec3& at(int frame, int joint) const { return joints[static_cast<size_t>(frame) * kNumJoints + joint]; }
    // The frame shown at `seconds` on the scene's timeline: round(seconds * fps), clamped to the
    // motion (a shorter motion holds its last pose).
    int frame_at(double seconds) const;
    double duration_seconds() const { return frames() > 1 ? (frames() - 1) / static_cast<double>(fps) : 0.0; }
};

// Converts a motion to the display frame and computes its foot contacts, bounds and floor.
// Throws InputError when the motion has no frames. Label: motion.label.
SceneMotion prepare_scene_motion(const Motion& motion);

// Colours of the paper figures and of the stage. Tests perturb these to prove the goldens see it.
struct SceneStyle {
    std::array<glm::vec3, kNumChains> chain_colors = {{
        {0.10f, 0.10f, 0.11f},  // spine: black
        {0.96f, 0.55f, 0.10f},  // left arm: orange
        {0.62f, 0.08f, 0.07f},  // right arm: dark red
        {0.13f, 0.32f, 0.78f},  // left leg: blue
        {0.05f, 0.58f, 0.56f},  // right leg: teal
    }};
    glm::vec3 background_top{0.97f, 0.97f, 0.98f};     // vertical gradient, light
    glm::vec3 background_bottom{0.86f, 0.87f, 0.89f};
    glm::vec3 ground{0.80f, 0.80f, 0.82f};             // grey floor
    glm::vec3 grid{0.62f, 0.63f, 0.66f};
    glm::vec3 contact_planted{0.10f, 0.75f, 0.25f};    // foot on the ground and still: green
    glm::vec3 contact_sliding{0.95f, 0.10f, 0.60f};    // foot on the ground but moving: magenta
    glm::vec3 label{0.15f, 0.15f, 0.17f};
    float bone_radius = 0.030f;   // metres
    float joint_radius = 0.040f;
    float trajectory_width = 0.035f;
};

struct SceneOptions {
    SceneLayout layout = SceneLayout::kOverlay;
    bool foot_contact = true;  // colour the heels/toes by FootState
    bool trajectory = true;    // root path on the ground: faint whole path, solid up to now
    bool grid = true;          // ground plane with a grid at the floor height
    bool labels = true;        // SceneMotion::label above each body
    int sequence = 0;          // K >= 2: K evenly spaced poses of each motion, light -> full colour
    // Sequence stills: metres between successive poses along the body's left-right axis, so a
    // motion that stays in place (a kick, a bow) reads as a film strip instead of a pile of
    // poses. < 0: automatic (0.55 m when the root moves less than 0.3 m between shown poses,
    // else 0); 0: every pose where it is.
    float sequence_spacing = -1.0f;
    float row_gap = 0.5f;      // metres between neighbouring paths in the row layout
    std::string caption;       // drawn at the image's top-left corner ("" none): a contact sheet's names
    SceneStyle style;
};

struct Scene {
    std::vector<SceneMotion> motions;
    double time = 0.0;  // seconds on the common timeline (frame N of a 12.5-fps motion: N / 12.5)
    SceneOptions options;
};

// The colours of every front end: motion i gets palette_color(i) (the window's sample list shows
// the same swatch) at strength 0.55 when more than one motion is visible; a single visible motion
// keeps the paper's chain colours.
void assign_default_tints(Scene& scene);
glm::vec3 palette_color(int index);

// Offsets added to each motion (display frame): zeros for kOverlay; for kRow, motion i is
// shifted along the lane axis (X, or Z when the main direction of travel is closer to X) so the
// extents of the whole paths on that axis sit side by side with row_gap between them, centred on
// the origin. Invisible motions get no slot.
std::vector<glm::vec3> layout_offsets(const Scene& scene);
// Bounds of every visible motion over all frames, offsets applied (what auto-framing fits).
Bounds scene_bounds(const Scene& scene);
// Lowest floor_y of the visible motions (0 when none): where the ground is drawn.
float scene_floor(const Scene& scene);
// Centroid of the visible roots at scene.time, offsets applied (what kFollow looks at).
glm::vec3 scene_current_root(const Scene& scene);
// The azimuth (degrees, camera.h convention) of the automatic 3/4 view of the front: the average
// facing direction of the visible bodies plus 35 degrees, or plus 60 degrees when they travel
// (roots more than 0.5 m RMS from their mean), so a walk's path spreads across the image.
float scene_preferred_azimuth(const Scene& scene);
// Everything resolve_camera needs: the points to frame (every visible joint of every frame, offsets
// applied, long motions subsampled to at most ~6000 points; for a sequence still, the poses shown), their bounds, the current root, the
// floor and the preferred azimuth.
CameraScene camera_scene(const Scene& scene);
// Longest visible duration in seconds.
double scene_duration(const Scene& scene);
// Sequence stills: where pose k of the K shown of motion `index` is moved (zero unless the spacing
// applies, see SceneOptions::sequence_spacing); layout offsets not included.
glm::vec3 sequence_pose_offset(const Scene& scene, int index, int k);
// K frame indices evenly spaced over [0, frames-1], first and last included (K >= 2).
std::vector<int> sequence_frames(int frames, int k);

}  // namespace tv
