# The motion core: plain C++17 and GLM, no GL, no torch.
file(GLOB MOTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tv_motion STATIC ${MOTION_SOURCES})
target_include_directories(tv_motion PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tv_motion PUBLIC glm::glm nlohmann_json::nlohmann_json)
target_compile_options(tv_motion PRIVATE -Wall -Wextra)
