# TEMPORARY scaffold: the model layer arrives with issue 4.
add_library(tv_model INTERFACE)
