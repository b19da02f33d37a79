// scene_renderer.h: draws a Scene (scene.h) with OpenGL 3.3 core in the style of the TEMOS paper
// figures: bones as shaded capsules coloured per chain, joint spheres, a grey ground with a grid at
// the floor height, the root trajectory on the ground, foot contacts, labels, a light background.
//
// The ONE drawing path of the project: the GLFW window (app/gui) and the headless snapshots
// (app/render_cli.cpp, through an OffscreenTarget on an OSMesa context) both call render() on the
// framebuffer they have bound. Output is deterministic for a given scene, camera and size (no
// MSAA, no dithering, no time-dependent state), which the golden-image tests rely on.
//
// Typical use (window):
//   auto ctx = ...; ctx->make_current(); load_gl_functions(ctx->proc_loader());
//   SceneRenderer renderer;                       // compiles shaders, builds meshes
//   Scene scene; scene.motions.push_back(prepare_scene_motion(motion)); assign_default_tints(scene);
//   Camera camera;                                 // kAuto
//   each frame: scene.time = t; Camera shown = renderer.render(scene, camera, w, h);
//   on mouse drag: camera = shown; camera_orbit(camera, dx, dy);   // now kOrbit, no jump
#pragma once

#include <memory>
#include <string>

#include "renderer/camera.h"
#include "renderer/scene.h"

namespace tv {

class SceneRenderer {
public:
    // Needs a current OpenGL 3.3 core context whose entry points were loaded with
    // load_gl_functions (gl_context.h). Compiles the embedded shaders (shaders/*.glsl) and builds
    // the meshes; throws std::runtime_error naming the shader on a compile/link failure.
    SceneRenderer();
    ~SceneRenderer();
    SceneRenderer(const SceneRenderer&) = delete;
    SceneRenderer& operator=(const SceneRenderer&) = delete;

    // Clears and draws `scene` into the currently bound framebuffer, viewport 0,0,width,height.
    // The camera is resolved first (resolve_camera: auto-framing, follow, presets) from the scene;
    // the resolved camera is returned so the caller can show it or start a mouse orbit from it.
    // Leaves blending/depth state as it found the defaults (depth test off, blend off), so an
    // ImGui pass can follow directly.
    Camera render(const Scene& scene, const Camera& camera, int width, int height);

    // Device pixels per logical pixel (2 for a 2x supersampled snapshot or a HiDPI window): grid
    // line widths scale with it so the image looks the same at any resolution. Default 1.
    void set_pixel_ratio(float ratio);

    // The camera render() would use, without drawing (for the GUI and tests).
    static Camera resolved_camera(const Scene& scene, const Camera& camera, int width, int height);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace tv
