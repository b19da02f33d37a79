// glfw_context.cpp: see glfw_context.h. The only GUI file that includes GLFW's header together
// with a context; GLFW_INCLUDE_NONE keeps the system GL/gl.h out, the loader is glad's.
#include "app/gui/glfw_context.h"

#include <algorithm>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

// Last: Xlib's macros (None, Bool, Status) must not reach other headers.
#include <X11/Xlib.h>

namespace tv {

namespace {

std::string last_glfw_error() {
    const char* description = nullptr;
    glfwGetError(&description);
    return description ? description : "unknown GLFW error";
}

int g_open_windows = 0;

// Xlib's default handlers print and call exit(), whose static destructors then run while the
// worker thread still uses the model: a segfault instead of a message. A protocol error (a bad
// request) is reported and survived; a lost connection ends the process at once, exit 1.
int report_x_error(Display*, XErrorEvent* e) {
    std::fprintf(stderr, "temos-viz: X error %d (request %d.%d) ignored\n", e->error_code, e->request_code,
                 e->minor_code);
    return 0;
}

int exit_on_lost_x_connection(Display*) {
    std::fputs("temos-viz: the connection to the X server was lost; exiting\n", stderr);
    std::_Exit(1);
}

}  // namespace

std::unique_ptr<GlfwContext> GlfwContext::open(const WindowOptions& options) {
    if (g_open_windows == 0 && !glfwInit())
        throw std::runtime_error("cannot open a window: " + last_glfw_error() +
                                 " (no display? use --headless, or run under xvfb-run)");
    XSetErrorHandler(report_x_error);
    XSetIOErrorHandler(exit_on_lost_x_connection);
    // A write to a dead X server raises SIGPIPE, which would end the process before Xlib reports
    // the lost connection; ignored, the write fails and the handler above speaks.
    std::signal(SIGPIPE, SIG_IGN);
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_RESIZABLE, options.resizable ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_SAMPLES, 0);  // the viewport renders into its own FBO; the window needs none
    GLFWwindow* window = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
    if (!window) {
        const std::string message = last_glfw_error();
        if (g_open_windows == 0) glfwTerminate();
        throw std::runtime_error("cannot create an OpenGL 3.3 core window: " + message);
    }
    ++g_open_windows;
    glfwMakeContextCurrent(window);
    glfwSwapInterval(options.vsync ? 1 : 0);
    return std::unique_ptr<GlfwContext>(new GlfwContext(window));
}

GlfwContext::~GlfwContext() {
    glfwDestroyWindow(window_);
    if (--g_open_windows == 0) glfwTerminate();
}

void GlfwContext::make_current() { glfwMakeContextCurrent(window_); }

GlProcLoader GlfwContext::proc_loader() const {
    // GLFWglproc and tv::GlProc are both `void (*)()`.
    return reinterpret_cast<GlProcLoader>(&glfwGetProcAddress);
}

bool GlfwContext::should_close() const { return glfwWindowShouldClose(window_) != 0; }
void GlfwContext::request_close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void GlfwContext::swap_buffers() { glfwSwapBuffers(window_); }

void GlfwContext::wait_events(double timeout_seconds) {
    if (timeout_seconds <= 0.0) glfwPollEvents();
    else glfwWaitEventsTimeout(timeout_seconds);
}

void GlfwContext::set_size(int width, int height) {
    // A size of 0 is an X protocol error, which Xlib answers by exiting the process under the
    // worker thread's feet: never ask for one.
    glfwSetWindowSize(window_, std::max(64, width), std::max(64, height));
}
void GlfwContext::framebuffer_size(int* width, int* height) const { glfwGetFramebufferSize(window_, width, height); }
void GlfwContext::window_size(int* width, int* height) const { glfwGetWindowSize(window_, width, height); }
void GlfwContext::set_title(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }

void GlfwContext::set_drop_handler(std::function<void(const std::vector<std::string>&)> handler) {
    drop_handler_ = std::move(handler);
    // ImGui's GLFW backend keeps its own state elsewhere, so the user pointer is free for this.
    glfwSetWindowUserPointer(window_, this);
    glfwSetDropCallback(window_, &GlfwContext::on_drop);
}

void GlfwContext::on_drop(GLFWwindow* window, int count, const char** paths) {
    auto* self = static_cast<GlfwContext*>(glfwGetWindowUserPointer(window));
    if (!self || !self->drop_handler_) return;
    self->drop_handler_(std::vector<std::string>(paths, paths + count));
}

}  // namespace tv
