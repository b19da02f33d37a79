// gl_context.h: the small interface behind which OpenGL contexts are created, so the one
// SceneRenderer runs unchanged in the GLFW window (app/gui, a GlfwContext) and headless (OSMesa,
// osmesa_context.cpp; an EGL surfaceless backend could be added here later).
//
// This header includes no GL header on purpose: the context backends include GL/gl.h or
// GL/osmesa.h (or GLFW), the drawing code includes the glad loader, and the two never meet in
// one translation unit.
#pragma once

#include <memory>
#include <string>

namespace tv {

using GlProc = void (*)();
using GlProcLoader = GlProc (*)(const char* name);  // glfwGetProcAddress, OSMesaGetProcAddress, ...

class GlContext {
public:
    virtual ~GlContext() = default;
    // Makes this context current on the calling thread.
    virtual void make_current() = 0;
    // The function-pointer lookup of this context's GL library (what load_gl_functions needs).
    virtual GlProcLoader proc_loader() const = 0;
    // "osmesa", "glfw", ... for --verbose and error messages.
    virtual const char* backend_name() const = 0;
};

// Loads the OpenGL 3.3 core entry points (the glad loader generated at build time) for the
// CURRENT context. Call once after creating a context and making it current, before constructing
// a SceneRenderer. Throws std::runtime_error when the context offers less than OpenGL 3.3.
void load_gl_functions(GlProcLoader loader);

// GL_RENDERER and GL_VERSION of the current context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits);
// 4.5 (Core Profile) Mesa 22.3.6". Needs load_gl_functions first.
std::string gl_renderer_string();

// A headless OpenGL 3.3 core context through OSMesa (Mesa's llvmpipe software rasteriser): needs no
// X server and no DISPLAY. It is current and its functions are loaded when this returns. It has no
// usable default framebuffer: draw into an OffscreenTarget (offscreen.h). Throws
// std::runtime_error when OSMesa cannot create a 3.3 core context.
std::unique_ptr<GlContext> create_headless_context();

}  // namespace tv
