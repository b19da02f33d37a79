# App-layer tests: the CLI end to end (they run TEMOS_VIZ_BINARY) and the app state.
tv_add_layer_tests(app LIBS tv_motion)
