# App-layer tests: the CLI end to end (they run TEMOS_VIZ_BINARY), the app state (state_*_test.cpp,
# linked against tv_app_state), the session against the CLI (session_test.cpp) and the window under xvfb-run (gui_*_test.cpp; PNG decoding from the
# renderer library).
tv_add_layer_tests(app LIBS tv_motion tv_app_state tv_session tv_app_cli tv_app_model tv_app_training tv_renderer)
