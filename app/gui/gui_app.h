// gui_app.h: the temos-viz window: type a sentence, sample diverse motions, compare them, scrub the
// timeline, interpolate in latent space, explore the latent map, import and export.
//
// Started by run_gui (app/gui_main.cpp). The app state lives in app/state/ (plain C++, unit
// tested); this class owns the window, the renderer and the model, draws the panels with Dear ImGui
// and sends every model call to the RequestWorker, so the window never waits on the network.
// Only the worker thread touches the model; only the UI thread touches the state the panels read.
#pragma once

#include <memory>

#include "app/cli.h"

namespace tv {

class GuiApp {
public:
    explicit GuiApp(const CliParams& params);
    ~GuiApp();
    GuiApp(const GuiApp&) = delete;
    GuiApp& operator=(const GuiApp&) = delete;

    // Runs until the window closes (or the --gui-script ends). Returns the process exit code:
    // 0, or 1 when a script expectation failed or the script met an error.
    int run();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace tv
