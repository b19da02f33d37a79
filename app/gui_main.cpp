// gui_main.cpp: `temos-viz` without --headless: the GLFW + Dear ImGui window (app/gui/gui_app.h).
// Built without the window (TEMOS_VIZ_BUILD_GUI=OFF), it says so and points to --headless.
#include <stdexcept>

#include "app/commands.h"
#include "motion/error.h"

#ifdef TEMOS_VIZ_HAVE_GUI
#include "app/gui/gui_app.h"
#endif

namespace tv {

int run_gui(const CliParams& params) {
#ifdef TEMOS_VIZ_HAVE_GUI
    GuiApp app(params);
    return app.run();
#else
    if (!params.gui_script.empty()) throw InputError("--gui-script: this build has no window (TEMOS_VIZ_BUILD_GUI=OFF)");
    throw std::runtime_error("this build has no window (configured with TEMOS_VIZ_BUILD_GUI=OFF): use --headless");
#endif
}

}  // namespace tv
