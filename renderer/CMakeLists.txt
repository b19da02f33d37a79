# tv_renderer: the OpenGL 3.3 core scene renderer (one drawing path for the window and headless),
# the OSMesa headless context, offscreen targets and PNG I/O. Depends on tv_motion; no torch.
#
# Two generated pieces, both in the build tree (never committed):
#  - a glad GL 3.3 core loader (python3-glad), because no packaged loader works with both GLFW and
#    OSMesa contexts here (GLEW and epoxy fail under OSMesa); gladLoadGL(loadfunc) takes the
#    context's own get-proc-address;
#  - shaders/*.glsl embedded as string literals (embed_shaders.cmake), so the binary needs no files.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_program(TV_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT TV_PYTHON3)
  find_program(TV_PYTHON3 NAMES python3 REQUIRED)
endif()

set(GLAD_DIR ${CMAKE_CURRENT_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${GLAD_DIR}/src/gl.c ${GLAD_DIR}/include/glad/gl.h
  COMMAND ${TV_PYTHON3} -m glad --api gl:core=3.3 --reproducible --quiet --out-path ${GLAD_DIR} c
  COMMENT "Generating the glad OpenGL 3.3 core loader"
  VERBATIM)
add_library(tv_glad STATIC ${GLAD_DIR}/src/gl.c)
target_include_directories(tv_glad PUBLIC ${GLAD_DIR}/include)

file(GLOB SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
set(SHADER_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${SHADER_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${SHADER_CPP} -DSHADER_DIR=${PROJECT_SOURCE_DIR}/shaders
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding shaders/*.glsl"
  VERBATIM)

file(GLOB RENDERER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tv_renderer STATIC ${RENDERER_SOURCES} ${SHADER_CPP})
target_include_directories(tv_renderer PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${STB_INCLUDE_DIR})
target_link_libraries(tv_renderer PUBLIC tv_motion tv_glad PRIVATE PkgConfig::OSMESA)
target_compile_options(tv_renderer PRIVATE -Wall -Wextra)
