// gui_state.h: what the window's panels share. The session (app/session/session.h) holds the model,
// the samples, the timeline and the interpolation memo; this adds what only a window has: the forms
// the panels edit, the view, the file dialog, the messages and the benchmark figures.
//
// Each panel is a function over this state (panels.h), one file per panel, as in Dear ImGui's own
// demo: a panel reads what it shows and turns the user's edits into session requests. Everything
// here belongs to the UI thread.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <imgui.h>

#include "app/gui/file_dialog.h"
#include "app/gui/glfw_context.h"
#include "app/gui/gui_app.h"
#include "app/gui/viewport_target.h"
#include "app/session/session.h"
#include "app/state/settings.h"
#include "renderer/scene_renderer.h"

namespace tv {

// One end of the interpolation as the panel edits it: a sentence, or a motion file.
struct EndpointField {
    bool is_file = false;
    std::string value;  // the text, or the file path
    LatentEndpoint endpoint() const { return is_file ? LatentEndpoint::from_file(value) : LatentEndpoint::from_text(value); }
};

struct InterpolationForm {
    EndpointField a, b;
    float alpha = 0.5f;
    bool spherical = false;
    bool shared_eps = false;  // both ends sampled with one eps (seed and fact of the prompt panel)
    int strip_steps = 5;
    float requested_alpha = -1.0f;  // alpha of the decode in flight (-1: none)
    std::string status;
};

// What the viewport texture shows; the 3D pass is skipped when nothing in it changed (the motion
// advances at 12.5 fps, the window redraws at 60: most frames reuse the texture).
struct ViewportState {
    std::unique_ptr<SceneRenderer> renderer;
    ViewportTarget target;
    Camera camera;        // what the user asked for (mode, angles, ...)
    Camera shown_camera;  // what the renderer resolved last frame (start of a mouse drag)
    SceneOptions options;
    bool clean_feet = false;  // planted feet locked in what is shown and exported
    std::vector<float> drawn_signature;
    std::map<int, SceneMotion> prepared;  // prepared motions by sample id
    int prepared_version = -1;
    ImVec2 origin, size;  // where the 3D picture is in the window (scripts report it)
    bool drew_3d = false;  // this frame ran the 3D pass
};

struct LatentMapState {
    Pca2 pca;
    int fitted_for = -1;  // samples version + encodings the PCA was fitted on
};

struct BenchFigures {
    std::vector<double> idle_ms, busy_ms;
    std::vector<double> viewport_ms;  // the 3D pass alone (bench mode finishes the GPU around it)
    std::vector<double> reuse_ms;     // whole frames that reused the viewport picture (UI only)
    std::vector<double> enter_to_frame_ms;
    double sweep_seconds = 0;
    int sweep_updates = 0;
};

// The interpolation slider's benchmark: N new positions, each decoded before the next is asked.
struct SliderSweep {
    int remaining = 0;
    int total = 0;
    double started = 0;
};

struct GuiState {
    explicit GuiState(const GuiStart& s) : start(s), scripted(!s.gui_script.empty()), bench(s.bench) {}

    GuiStart start;
    bool scripted = false;
    bool bench = false;

    Session session;
    std::unique_ptr<GlfwContext> window;
    std::string gl_renderer;
    std::string default_dir;  // the shipped model's folder, "" when there is none
    GuiSettings settings;
    std::string settings_folder;
    FileDialog dialog;

    PromptRequest prompt;  // the prompt panel's form
    std::string last_generated_text;
    InterpolationForm interp;
    ViewportState view;
    LatentMapState map;

    // Messages of the status line.
    std::string error_message, info_message;
    double error_time = 0, info_time = 0;

    // Timing.
    double frame_ms = 0;
    double generate_submitted_at = 0;
    bool awaiting_first_frame = false;
    double last_enter_to_frame_ms = -1;
    BenchFigures figures;
    SliderSweep sweep;

    void set_error(const std::string& message);
    void set_info(const std::string& message);
    // Scripts (not benchmarks) hide timings, so their screenshots do not depend on the machine.
    bool show_timings() const { return !scripted || bench; }
    // What the viewport draws and export writes: the sample, with its planted feet locked when
    // "Clean feet" is on (the samples themselves stay raw model output).
    Motion shown_motion(const Motion& m) const;
};

double now_seconds();

}  // namespace tv
