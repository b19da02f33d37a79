# The model layer. Its public headers are torch-free.
#   tv_model_core  bundles, safetensors, tokenizers, GloVe tables, the default model's location, the
#                  latent interpolation: plain C++, linked by the temos-viz program itself.
#   tv_model       the network in LibTorch on the CPU (the files that include <torch/torch.h>, each
#                  ~15 s and 1 GB to compile); linked only into libtemos-viz-model.so (app/), which
#                  the program opens when a command needs the network, and into the tests.
find_package(Torch REQUIRED)
set(MODEL_TORCH_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/glove_backbone.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/temos.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/temos_bench.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/temos_net_torch.cpp)
file(GLOB MODEL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM MODEL_CORE_SOURCES ${MODEL_TORCH_SOURCES})

add_library(tv_model_core STATIC ${MODEL_CORE_SOURCES})
target_include_directories(tv_model_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tv_model_core PUBLIC tv_motion)
target_compile_options(tv_model_core PRIVATE -Wall -Wextra)
# The last place default_model.cpp looks for assets/default-model: the tree this build was configured
# from, so a build folder anywhere (cmake -B /elsewhere) finds the model.
set_property(SOURCE default_model.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             TEMOS_VIZ_CONFIGURED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_library(tv_model STATIC ${MODEL_TORCH_SOURCES})
target_include_directories(tv_model PUBLIC ${PROJECT_SOURCE_DIR})
# Debian's LibTorch parallelises with OpenMP and at::parallel_for is an inline template that opens
# its parallel region in the caller's file: without -fopenmp our own parallel loops run serially.
find_package(OpenMP REQUIRED)
target_link_libraries(tv_model PUBLIC tv_model_core tv_motion PRIVATE ${TORCH_LIBRARIES} OpenMP::OpenMP_CXX)
target_compile_options(tv_model PRIVATE -Wall -Wextra)
