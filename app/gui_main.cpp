// gui_main.cpp: `temos-viz` without --headless: the GLFW + Dear ImGui window (app/gui/gui_app.h).
// Built without the window (TEMOS_VIZ_BUILD_GUI=OFF), it says so and points to --headless.
#include <stdexcept>

#include "app/commands.h"
#include "app/model_commands.h"
#include "motion/error.h"

#ifdef TEMOS_VIZ_HAVE_GUI
#include "app/gui/gui_app.h"
#endif

namespace tv {

#ifdef TEMOS_VIZ_HAVE_GUI
namespace {

// The window's start from the command line: the only place that knows both.
GuiStart gui_start(const CliParams& p) {
    GuiStart s;
    s.model_dir = p.model_dir;
    s.motion_files = expand_motion_inputs(p.motion_files);  // a folder: its motion files
    s.texts = p.texts;
    s.interpolate = p.interpolate;
    s.samples = p.samples;
    s.seed = p.seed;
    s.fact = p.fact;
    s.mean = p.mean;
    if (p.duration.value > 0) s.duration_seconds = p.duration.in_frames ? p.duration.value / kTemosFps : p.duration.value;
    // --size given (anything but the defaults): it wins over the remembered size.
    if (p.width != CliParams{}.width || p.height != CliParams{}.height) {
        s.width = p.width;
        s.height = p.height;
    }
    s.gui_script = p.gui_script;
    s.bench = p.bench;
    return s;
}

}  // namespace
#endif

int run_gui(const CliParams& params) {
#ifdef TEMOS_VIZ_HAVE_GUI
    GuiApp app(gui_start(params));
    return app.run();
#else
    if (!params.gui_script.empty()) throw InputError("--gui-script: this build has no window (TEMOS_VIZ_BUILD_GUI=OFF)");
    throw std::runtime_error("this build has no window (configured with TEMOS_VIZ_BUILD_GUI=OFF): use --headless");
#endif
}

}  // namespace tv
