# The GoogleTest suite, grouped by layer (tests/<layer>/ mirrors the source tree).
# Every tests/<layer>/*_test.cpp becomes one executable and one ctest test named <layer>_<stem>.
# Tests that need ../shared/data read TEMOS_VIZ_DATA (and TEMOS_VIZ_UNPACKED for the unpacked
# Bandai Namco archives) and skip with a message when they are unset.
find_package(GTest REQUIRED)

add_library(tv_test_support STATIC test_support.cpp)
target_include_directories(tv_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tv_test_support PUBLIC GTest::gtest GTest::gtest_main tv_motion)

# tv_add_layer_tests(layer LIBS lib...): one test executable per *_test.cpp in tests/<layer>/.
function(tv_add_layer_tests layer)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  foreach(src ${test_sources})
    get_filename_component(stem ${src} NAME_WE)
    string(REGEX REPLACE "_test$" "" stem ${stem})
    set(target test_${layer}_${stem})
    add_executable(${target} ${src})
    target_link_libraries(${target} PRIVATE tv_test_support ${ARG_LIBS})
    target_compile_definitions(${target} PRIVATE
      TEMOS_VIZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      TEMOS_VIZ_BINARY="$<TARGET_FILE:temos-viz>")
    set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    add_test(NAME ${layer}_${stem} COMMAND ${target})
    set_tests_properties(${layer}_${stem} PROPERTIES LABELS ${layer} TIMEOUT 900)
  endforeach()
endfunction()

tv_add_layer_tests(motion LIBS tv_motion)
include(${CMAKE_CURRENT_SOURCE_DIR}/model/tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/train/tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/renderer/tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/app/tests.cmake OPTIONAL)
