// headless_renderer.h: scenes to images without a window: an OSMesa context, the SceneRenderer
// and an offscreen target, with optional supersampling. What --render/--frames/--video, the
// golden-image tests and --bench-render use.
//
// Supersampling (render at k x k the size, then a box filter on the CPU) gives smooth edges with
// fully deterministic output, unlike MSAA whose sample patterns vary between rasterisers.
#pragma once

#include <memory>
#include <string>

#include "renderer/camera.h"
#include "renderer/gl_context.h"
#include "renderer/offscreen.h"
#include "renderer/scene.h"
#include "renderer/scene_renderer.h"

namespace tv {

// The supersampling factor used for snapshots of width x height: 2 while the enlarged image stays
// within 4096 x 4096 pixels (memory and time), 1 otherwise.
int default_supersample(int width, int height);

// Box-filters an image down by an integer factor (width and height must be multiples of it).
Image downsample(const Image& image, int factor);

class HeadlessRenderer {
public:
    // Creates the OSMesa context and compiles the renderer. Throws std::runtime_error on failure.
    HeadlessRenderer();
    ~HeadlessRenderer();

    // Renders one image of width x height, supersampled by `supersample` (1 = none).
    Image render(const Scene& scene, const Camera& camera, int width, int height, int supersample);
    // Renders without reading back (for the benchmark): waits for the GPU to finish.
    void render_only(const Scene& scene, const Camera& camera, int width, int height);

    // GL_RENDERER; GL_VERSION of the context (what goldens record).
    const std::string& renderer_string() const { return renderer_string_; }
    SceneRenderer& scene_renderer() { return *renderer_; }

private:
    OffscreenTarget& target(int width, int height);

    std::unique_ptr<GlContext> context_;
    std::unique_ptr<SceneRenderer> renderer_;
    std::unique_ptr<OffscreenTarget> target_;
    std::string renderer_string_;
};

}  // namespace tv
