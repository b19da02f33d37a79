# The model layer: LibTorch on the CPU. Its public headers are torch-free; only a few .cpp files
# include <torch/torch.h> (each such TU costs ~15 s and 1 GB to compile).
find_package(Torch REQUIRED)
file(GLOB MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tv_model STATIC ${MODEL_SOURCES})
target_include_directories(tv_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tv_model PUBLIC tv_motion PRIVATE ${TORCH_LIBRARIES})
target_compile_options(tv_model PRIVATE -Wall -Wextra)
# The last place default_model.cpp looks for assets/default-model: the tree this build was configured
# from, so a build folder anywhere (cmake -B /elsewhere) finds the model.
set_property(SOURCE default_model.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             TEMOS_VIZ_CONFIGURED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
