// panels.h: the window's panels, one file each, over the shared GuiState (gui_state.h). gui_app.cpp
// lays them out and runs the frame loop; the menus, shortcuts and the script runner call the
// actions declared with them.
#pragma once

#include <string>
#include <vector>

#include <imgui.h>

#include "app/gui/gui_state.h"

namespace tv {

// menu_bar.cpp: File, View, Help and the frame time.
void draw_menu_bar(GuiState& s);

// status_bar.cpp: the last message, what the worker does, the Enter-to-frame time.
void draw_status_bar(GuiState& s, const ImVec2& pos, const ImVec2& size);

// prompt_panel.cpp: model line, prompt, duration, samples, seed, diversity, history, examples.
void draw_prompt_panel(GuiState& s);
void generate_from_prompt(GuiState& s);  // Enter: the form as a request to the session
void roll_seed(GuiState& s);

// samples_panel.cpp: the list of motions (show, solo, seed, export tick, remove).
void draw_samples_panel(GuiState& s);

// viewport_panel.cpp: the toolbar and the 3D picture with its overlays and mouse camera.
void draw_viewport(GuiState& s);
void set_follow(GuiState& s, bool on);
void set_camera_preset(GuiState& s, CameraMode mode);
void set_clean_feet(GuiState& s, bool on);
void toggle_row_layout(GuiState& s);

// timeline_panel.cpp: play, step, scrub, speed, loop.
void draw_timeline(GuiState& s);

// interpolation_panel.cpp: the two ends, the alpha slider, path and latent choices, the strip.
void draw_interpolation_panel(GuiState& s);
void interpolate_at_alpha(GuiState& s);  // the slider's alpha
void interpolate_strip(GuiState& s);     // strip_steps alphas in one batch

// latent_map_panel.cpp: the PCA of the latents on screen; a click decodes a point.
void draw_latent_map(GuiState& s);

// dialogs.cpp: the file dialogs and what their results do.
extern const std::vector<std::string> kMotionFileTypes;  // what the dialogs offer to import
void open_import_dialog(GuiState& s);
void open_export_dialog(GuiState& s);
void open_snapshot_dialog(GuiState& s);
void open_model_dialog(GuiState& s);
void handle_dialog(GuiState& s);
void export_selected(GuiState& s, const std::string& path);
void save_snapshot(GuiState& s, const std::string& path);

}  // namespace tv
