cmake_minimum_required(VERSION 3.25)
project(temos_viz LANGUAGES C CXX)

# temos-viz: a native TEMOS re-implementation with an OpenGL viewer.
# Layers (dependencies point one way):
#   motion/   skeleton, features, metrics, import/export  (C++ + GLM only)
#   model/    LibTorch inference: tokenizer, encoders, decoder, bundles
#   renderer/ OpenGL 3.3 scene renderer, GLFW and OSMesa contexts (no torch)
#   train/    dataset cache, phrasings, trainer, recogniser, evaluation (on model/)
#   app/      the temos-viz CLI and the Dear ImGui front end

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(TEMOS_VIZ_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TEMOS_VIZ_BUILD_GUI "Build the GLFW + Dear ImGui window" ON)

find_package(glm REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(motion)
add_subdirectory(model)
add_subdirectory(renderer)
add_subdirectory(train)
add_subdirectory(app)

if(TEMOS_VIZ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
