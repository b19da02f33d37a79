# The temos-viz program: the CLI front ends (app/*.cpp) and, when enabled, the window (app/gui/);
# everything that needs LibTorch is in libtemos-viz-model.so, opened on first use.

# The app state (app/state/): timeline, samples, history, interpolation cache, worker, settings, the
# GUI script parser. Plain C++ with no GL and no ImGui, so the unit tests link it without a window;
# from the model layer it uses only torch-free headers (the latent interpolation).
file(GLOB APP_STATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/state/*.cpp)
add_library(tv_app_state STATIC ${APP_STATE_SOURCES})
target_include_directories(tv_app_state PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tv_app_state PUBLIC tv_motion tv_model nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(tv_app_state PRIVATE -Wall -Wextra)

# The session (app/session/): the model, the worker, the samples, the timeline and the interpolation
# memo behind the window, as one API with typed requests and results. Plain C++, no ImGui, no GL.
file(GLOB APP_SESSION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/session/*.cpp)
add_library(tv_session STATIC ${APP_SESSION_SOURCES})
target_include_directories(tv_session PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tv_session PUBLIC tv_app_state tv_model tv_motion)
target_compile_options(tv_session PRIVATE -Wall -Wextra)

# The program's own front ends, which work on motion files (headless import, info, render, export,
# bulk stills and exports, the start-up benchmark, the command line itself) and open the model layer only when a command needs it
# (model_library.cpp). A library so that the tests can call the CLI's code.
add_library(tv_app_cli STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/cli.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/headless.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/export_cli.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/render_cli.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bulk_cli.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bench_startup_cli.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_library.cpp)
target_include_directories(tv_app_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tv_app_cli PUBLIC tv_motion tv_model_core tv_renderer Threads::Threads ${CMAKE_DL_LIBS})
target_compile_options(tv_app_cli PRIVATE -Wall -Wextra)
set_property(SOURCE model_library.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             TEMOS_VIZ_BUILT_LIBRARY_DIR="${CMAKE_BINARY_DIR}/bin")

# The front ends that run the network (model_commands.h), in two libraries the program opens on
# first use: generation, the inference benchmark and the window with LibTorch in
# libtemos-viz-model.so; training and evaluation in libtemos-viz-train.so.
add_library(tv_app_model STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/generate_cli.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bench_cli.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gui_main.cpp)
target_include_directories(tv_app_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tv_app_model PUBLIC tv_app_cli tv_motion tv_model tv_renderer Threads::Threads)
target_compile_options(tv_app_model PRIVATE -Wall -Wextra)

add_library(tv_app_training STATIC ${CMAKE_CURRENT_SOURCE_DIR}/train_cli.cpp)
target_include_directories(tv_app_training PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tv_app_training PUBLIC tv_app_cli tv_motion tv_model tv_train Threads::Threads)
target_compile_options(tv_app_training PRIVATE -Wall -Wextra)

foreach(lib model train)
  if(lib STREQUAL "model")
    set(front tv_app_model)
    set(entry model_library_entry.cpp)
  else()
    set(front tv_app_training)
    set(entry training_library_entry.cpp)
  endif()
  add_library(temos-viz-${lib} SHARED ${CMAKE_CURRENT_SOURCE_DIR}/${entry})
  target_link_libraries(temos-viz-${lib} PRIVATE ${front})
  target_compile_options(temos-viz-${lib} PRIVATE -Wall -Wextra)
  set_target_properties(temos-viz-${lib} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
                        CXX_VISIBILITY_PRESET hidden)
endforeach()

# The program links no LibTorch: main.cpp over tv_app_cli. Building it builds both libraries.
add_executable(temos-viz ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_include_directories(temos-viz PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(temos-viz PRIVATE tv_app_cli Threads::Threads)
target_compile_options(temos-viz PRIVATE -Wall -Wextra)
add_dependencies(temos-viz temos-viz-model temos-viz-train)

# The window: GLFW + Dear ImGui over the session. It does not link the training layer (tv_train),
# and nothing under app/gui/ includes the CLI's headers. Debian's libimgui-dev ships the core as a
# static library and the GLFW/OpenGL3 backends only as sources, which are compiled here from where
# the package puts them.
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
  add_library(tv_app_gui STATIC ${APP_GUI_SOURCES})
  target_include_directories(tv_app_gui PUBLIC ${PROJECT_SOURCE_DIR})
  # Xlib for the window's X error handlers (app/gui/glfw_context.cpp).
  find_package(X11 REQUIRED)
  target_link_libraries(tv_app_gui PUBLIC tv_session tv_renderer tv_imgui_backends tv_glad X11::X11)
  target_compile_options(tv_app_gui PRIVATE -Wall -Wextra)
  set_property(SOURCE gui_main.cpp APPEND PROPERTY COMPILE_DEFINITIONS TEMOS_VIZ_HAVE_GUI=1)
  target_link_libraries(tv_app_model PUBLIC tv_app_gui)
endif()

# cmake --install: the binary in bin/, the model library in lib/temos-viz/ (where model_library.cpp
# looks for it) and the default model in share/temos-viz/, where model/default_model.cpp looks for
# it (<exe dir>/../share/temos-viz/default-model).
install(TARGETS temos-viz RUNTIME DESTINATION bin)
install(TARGETS temos-viz-model temos-viz-train LIBRARY DESTINATION lib/temos-viz)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/default-model DESTINATION share/temos-viz)
install(FILES ${PROJECT_SOURCE_DIR}/assets/MODEL_CARD.md DESTINATION share/temos-viz)

# The layering the window depends on, checked at configure time: nothing the window's library
# (libtemos-viz-model.so) links reaches the training layer or the CLI's model front ends (the window
# gets its latent-map sentences from the bundle, not from train/).
function(tv_collect_links target out)
  set(seen ${${out}})
  get_target_property(links ${target} LINK_LIBRARIES)
  if(links)
    foreach(lib ${links})
      if(TARGET ${lib} AND NOT lib IN_LIST seen)
        list(APPEND seen ${lib})
        tv_collect_links(${lib} seen)
      endif()
    endforeach()
  endif()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()
set(gui_links "")
tv_collect_links(temos-viz-model gui_links)
if("tv_train" IN_LIST gui_links OR "tv_app_training" IN_LIST gui_links)
  message(FATAL_ERROR "libtemos-viz-model.so (the window) links the training layer: ${gui_links}")
endif()
if(TARGET tv_app_gui)
  set(gui_links "")
  tv_collect_links(tv_app_gui gui_links)
  if("tv_app_cli" IN_LIST gui_links)
    message(FATAL_ERROR "tv_app_gui links the CLI: ${gui_links}")
  endif()
endif()
