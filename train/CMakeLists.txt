# The training layer: the Bandai Namco dataset cache, the label phrasings, the trainer, the motion
# recogniser and the evaluation. It builds on the model layer's network; the window does not need it.
find_package(Torch REQUIRED)
file(GLOB TRAIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tv_train STATIC ${TRAIN_SOURCES})
target_include_directories(tv_train PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tv_train PUBLIC tv_model tv_motion PRIVATE ${TORCH_LIBRARIES})
target_compile_options(tv_train PRIVATE -Wall -Wextra)
# communicator.cpp is the one file that includes ProcessGroupGloo.hpp, which Debian's torch headers
# guard with USE_C10D_GLOO (the Gloo headers come from libgloo-dev; the code is in libtorch_cpu).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/communicator.cpp PROPERTIES COMPILE_DEFINITIONS USE_C10D_GLOO)
