# The temos-viz executable: the CLI front ends (app/*.cpp) and, when enabled, the window (app/gui/).

# The app state (app/state/): timeline, samples, history, interpolation cache, worker, settings, the
# GUI script parser. Plain C++ with no GL and no ImGui, so the unit tests link it without a window;
# from the model layer it uses only torch-free headers (the latent interpolation).
file(GLOB APP_STATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/state/*.cpp)
add_library(tv_app_state STATIC ${APP_STATE_SOURCES})
target_include_directories(tv_app_state PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tv_app_state PUBLIC tv_motion tv_model nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(tv_app_state PRIVATE -Wall -Wextra)

file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(temos-viz ${APP_SOURCES})
target_include_directories(temos-viz PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(temos-viz PRIVATE tv_motion tv_model tv_train tv_renderer tv_app_state Threads::Threads)
target_compile_options(temos-viz PRIVATE -Wall -Wextra)

# The window: GLFW + Dear ImGui. Debian's libimgui-dev ships the core as a static library and the
# GLFW/OpenGL3 backends only as sources, which are compiled here from where the package puts them.
if(TEMOS_VIZ_BUILD_GUI)
  find_package(glfw3 REQUIRED)
  set(IMGUI_BACKENDS_DIR /usr/share/doc/libimgui-dev/examples/backends CACHE PATH
      "Folder with imgui_impl_glfw.cpp and imgui_impl_opengl3.cpp (Debian libimgui-dev)")
  find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
  find_library(IMGUI_LIBRARY imgui REQUIRED)
  add_library(tv_imgui_backends STATIC
    ${IMGUI_BACKENDS_DIR}/imgui_impl_glfw.cpp
    ${IMGUI_BACKENDS_DIR}/imgui_impl_opengl3.cpp)
  target_include_directories(tv_imgui_backends PUBLIC ${IMGUI_INCLUDE_DIR} ${IMGUI_INCLUDE_DIR}/backends)
  # Debian builds libimgui.a against the system stb (stb_truetype, stb_rect_pack) in libstb.
  find_library(STB_LIBRARY stb REQUIRED)
  target_link_libraries(tv_imgui_backends PUBLIC ${IMGUI_LIBRARY} ${STB_LIBRARY} glfw ${CMAKE_DL_LIBS})

  file(GLOB APP_GUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui/*.cpp)
  target_sources(temos-viz PRIVATE ${APP_GUI_SOURCES})
  target_compile_definitions(temos-viz PRIVATE TEMOS_VIZ_HAVE_GUI=1)
  # Xlib for the window's X error handlers (app/gui/glfw_context.cpp).
  find_package(X11 REQUIRED)
  target_link_libraries(temos-viz PRIVATE tv_imgui_backends tv_glad X11::X11)
endif()

# cmake --install: the binary in bin/ and the default model in share/temos-viz/, where
# model/default_model.cpp looks for it (<exe dir>/../share/temos-viz/default-model).
install(TARGETS temos-viz RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/default-model DESTINATION share/temos-viz)
install(FILES ${PROJECT_SOURCE_DIR}/assets/MODEL_CARD.md DESTINATION share/temos-viz)
