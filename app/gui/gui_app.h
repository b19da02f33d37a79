// gui_app.h: the temos-viz window: type a sentence, sample diverse motions, compare them, scrub the
// timeline, interpolate in latent space, explore the latent map, import and export.
//
// Started by run_gui (app/gui_main.cpp). The model, the samples, the timeline and the worker thread
// are the session's (app/session/session.h, plain C++, unit tested without a window); this class
// owns the window and the renderer and draws the panels (app/gui/panels.h, one file each) with Dear
// ImGui. Every model call goes through the session's worker, so the window never waits on the
// network; only the UI thread touches the state the panels read.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace tv {

// What the window starts with (app/gui_main.cpp fills it from the command line). Unset fields keep
// the remembered settings.
struct GuiStart {
    std::string model_dir;                  // the model to load (else the last one, else the default)
    std::vector<std::string> motion_files;  // imported at start
    std::vector<std::string> texts;         // the first is the prompt, generated at start
    std::vector<std::string> interpolate;   // two ends (texts or motion files) for the panel
    int samples = 1;
    long long seed = 0;
    double fact = 1.0;
    bool mean = false;
    double duration_seconds = 0;  // 0: remembered
    int width = 0, height = 0;    // 0: the size the window had when it was last closed
    std::string gui_script;       // drive the window from this script, then exit
    bool bench = false;           // with gui_script: print frame-time figures
};

class GuiApp {
public:
    explicit GuiApp(const GuiStart& start);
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
