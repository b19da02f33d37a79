// shader_sources.h: the GLSL sources of shaders/*.glsl, embedded into the binary at build time
// (renderer/embed_shaders.cmake), so temos-viz runs from any directory without asset files.
#pragma once

#include <string>

namespace tv {

// Source of shaders/<name> (e.g. "mesh.vert.glsl"); throws std::runtime_error when unknown.
const char* embedded_shader(const std::string& name);

}  // namespace tv
