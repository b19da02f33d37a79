// gl_functions.cpp: loading the glad OpenGL 3.3 core entry points for the current context, and
// the renderer string. The only context-independent file that includes the generated loader
// besides the drawing code (the context backends include GL/gl.h instead: see gl_context.h).
#include <glad/gl.h>

#include <stdexcept>
#include <string>

#include "renderer/gl_context.h"

namespace tv {

void load_gl_functions(GlProcLoader loader) {
    if (!loader) throw std::runtime_error("OpenGL: no function loader");
    const int version = gladLoadGL(reinterpret_cast<GLADloadfunc>(loader));
    if (version == 0) throw std::runtime_error("OpenGL: could not load the GL functions of the current context");
    const int major = GLAD_VERSION_MAJOR(version), minor = GLAD_VERSION_MINOR(version);
    if (major < 3 || (major == 3 && minor < 3))
        throw std::runtime_error("OpenGL 3.3 core needed, the context offers " + std::to_string(major) + "." +
                                 std::to_string(minor));
}

std::string gl_renderer_string() {
    const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    return std::string(renderer ? renderer : "?") + "; " + (version ? version : "?");
}

}  // namespace tv
