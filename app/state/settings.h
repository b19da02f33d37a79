// settings.h: what the window remembers between runs (the last request, view toggles, playback,
// interpolation choices, prompt history, the file dialog's folder), as a small JSON file next to
// ImGui's own imgui.ini under $XDG_CONFIG_HOME/temos-viz (or ~/.config/temos-viz).
//
// Loading never fails the start: a missing file gives defaults, a malformed one gives defaults plus a
// message the window shows once; out-of-range values are clamped.
#pragma once

#include <string>

#include "app/state/prompt_history.h"

namespace tv {

struct GuiSettings {
    PromptRequest request;        // prompt panel contents
    bool layout_row = false;      // samples side by side instead of overlaid
    bool follow_root = false;
    bool show_contacts = true;
    bool clean_feet = false;  // viewport "Clean feet": planted feet locked (display and export)
    bool show_trajectory = true;
    float speed = 1.0f;
    bool loop = true;
    std::string interp_a = "a person walks forward";
    std::string interp_b = "a person jumps";
    bool interp_a_file = false;
    bool interp_b_file = false;
    bool interp_spherical = false;   // slerp instead of lerp
    bool interp_shared_eps = false;  // both ends sampled with one eps (else their means)
    int strip_steps = 5;
    std::string last_dir;         // file dialog's starting folder
    std::string model_dir;        // last model chosen in the window (empty: the default model)
    int window_width = 1280;      // the window's size at the last exit
    int window_height = 720;
    PromptHistory history;
};

// $XDG_CONFIG_HOME/temos-viz, else $HOME/.config/temos-viz (not created here).
std::string settings_dir();

std::string settings_to_json(const GuiSettings& s);
// Parses what settings_to_json wrote. On a malformed document returns defaults and sets *error.
GuiSettings settings_from_json(const std::string& text, std::string* error);

// Reads <dir>/settings.json; missing file: defaults, no error.
GuiSettings load_settings(const std::string& dir, std::string* error);
// Writes <dir>/settings.json atomically, creating the folder. Throws on I/O failure.
void save_settings(const std::string& dir, const GuiSettings& s);

}  // namespace tv
