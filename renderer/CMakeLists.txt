# TEMPORARY scaffold: the renderer arrives with issue 3.
add_library(tv_renderer INTERFACE)
