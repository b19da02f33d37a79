// viewport_target.h: the texture the 3D viewport renders into, shown as an ImGui image, so the
// viewport is a panel like the others (resizable, with overlays) rather than the window background.
//
// The renderer's OffscreenTarget keeps its colour buffer private (it is for read-back); this one
// exposes a sampled texture and resizes with the panel. GL via the glad loader (load_gl_functions).
#pragma once

#include "renderer/offscreen.h"

namespace tv {

class ViewportTarget {
public:
    ViewportTarget() = default;
    ~ViewportTarget();
    ViewportTarget(const ViewportTarget&) = delete;
    ViewportTarget& operator=(const ViewportTarget&) = delete;

    // (Re)allocates when the size changed; binds the FBO and sets the viewport.
    void bind(int width, int height);
    // Back to the window's framebuffer.
    static void unbind();
    // The colour texture for ImGui::Image (GL name as a pointer-sized id).
    void* texture_id() const;
    int width() const { return width_; }
    int height() const { return height_; }
    // The last rendered picture, top-down rows (the PNG snapshot).
    Image read() const;

private:
    void release();
    int width_ = 0, height_ = 0;
    unsigned fbo_ = 0, color_ = 0, depth_ = 0;
};

// The window's framebuffer as it is now (the script's `screenshot`), top-down rows.
Image read_window_pixels(int width, int height);

}  // namespace tv
