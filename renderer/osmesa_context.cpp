// osmesa_context.cpp: the headless OpenGL context (OSMesa + Mesa's llvmpipe). Needs no X server
// and no DISPLAY. Includes GL/osmesa.h and therefore never the glad loader (gl_context.h).
#include <GL/osmesa.h>

#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "renderer/gl_context.h"

namespace tv {
namespace {

GlProc osmesa_proc(const char* name) { return reinterpret_cast<GlProc>(OSMesaGetProcAddress(name)); }

class OsmesaContext : public GlContext {
public:
    OsmesaContext() {
        // Rendering happens in FBOs; the context still needs a default buffer to be made current.
        buffer_.assign(kSize * kSize * 4, 0);
        const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                               OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                               OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
        context_ = OSMesaCreateContextAttribs(attribs, nullptr);
        if (!context_)
            throw std::runtime_error("OSMesa: could not create an OpenGL 3.3 core context (is libosmesa6 / Mesa llvmpipe installed?)");
        make_current();
    }
    ~OsmesaContext() override { OSMesaDestroyContext(context_); }

    void make_current() override {
        if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, kSize, kSize))
            throw std::runtime_error("OSMesa: could not make the context current");
    }
    GlProcLoader proc_loader() const override { return &osmesa_proc; }
    const char* backend_name() const override { return "osmesa"; }

private:
    static constexpr int kSize = 16;
    OSMesaContext context_ = nullptr;
    std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> create_headless_context() {
    auto context = std::make_unique<OsmesaContext>();
    load_gl_functions(context->proc_loader());
    return context;
}

}  // namespace tv
