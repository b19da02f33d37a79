# The temos-viz executable: the CLI front ends (app/*.cpp) and, when enabled, the window (app/gui/).
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(temos-viz ${APP_SOURCES})
target_include_directories(temos-viz PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(temos-viz PRIVATE tv_motion tv_model tv_renderer Threads::Threads)
target_compile_options(temos-viz PRIVATE -Wall -Wextra)
