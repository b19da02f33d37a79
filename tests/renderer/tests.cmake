# Renderer tests: camera/layout maths without pixels, golden images through OSMesa (llvmpipe), and
# the headless CLI end to end. Goldens live in tests/renderer/goldens/ with the GL renderer string
# that made each one; UPDATE_GOLDENS=1 rewrites them.
tv_add_layer_tests(renderer LIBS tv_renderer)
if(TARGET test_renderer_cli_render)
  add_dependencies(test_renderer_cli_render temos-viz)
endif()
