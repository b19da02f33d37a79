// glfw_context.h: the window's OpenGL context, the GLFW backend of the renderer's GlContext
// interface (renderer/gl_context.h), so the one SceneRenderer draws in the window exactly as it does
// headless through OSMesa.
//
// Used by the GUI only (app/gui/gui_app.cpp). The header exposes no GLFW type beyond an opaque
// pointer for ImGui's GLFW backend, so files that include the glad loader can include it.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "renderer/gl_context.h"

struct GLFWwindow;

namespace tv {

struct WindowOptions {
    int width = 1280;
    int height = 720;
    std::string title = "temos-viz";
    bool vsync = true;       // off for --bench, to measure frame time rather than the display rate
    bool resizable = true;
};

class GlfwContext : public GlContext {
public:
    // Opens a window with an OpenGL 3.3 core context and makes it current. Throws
    // std::runtime_error with GLFW's own message (e.g. no DISPLAY) when that is impossible.
    static std::unique_ptr<GlfwContext> open(const WindowOptions& options);
    ~GlfwContext() override;

    void make_current() override;
    GlProcLoader proc_loader() const override;
    const char* backend_name() const override { return "glfw"; }

    GLFWwindow* window() const { return window_; }
    bool should_close() const;
    void request_close();
    void swap_buffers();
    // Waits for events up to `timeout` seconds (0: just poll). An idle window sleeps here instead of
    // redrawing at full speed.
    void wait_events(double timeout_seconds);
    void set_size(int width, int height);
    void framebuffer_size(int* width, int* height) const;
    void window_size(int* width, int* height) const;
    void set_title(const std::string& title);
    // Files dropped onto the window (from a file manager), delivered during wait_events().
    void set_drop_handler(std::function<void(const std::vector<std::string>&)> handler);

private:
    explicit GlfwContext(GLFWwindow* window) : window_(window) {}
    static void on_drop(GLFWwindow* window, int count, const char** paths);
    GLFWwindow* window_;
    std::function<void(const std::vector<std::string>&)> drop_handler_;
};

}  // namespace tv
