// menu_bar.cpp: the main menu (see panels.h): File (import, export, snapshot, models), View (the
// viewport's toggles and camera presets), Help (the shortcuts), and the frame time on the right.
#include "app/gui/panels.h"
#include "motion/format.h"

namespace tv {
namespace {

void draw_file_menu(GuiState& s) {
    if (ImGui::MenuItem("Import motion...", "Ctrl+O")) open_import_dialog(s);
    if (ImGui::MenuItem("Export selected...", "Ctrl+E")) open_export_dialog(s);
    if (ImGui::MenuItem("Snapshot viewport...", "F12")) open_snapshot_dialog(s);
    ImGui::Separator();
    if (ImGui::MenuItem("Load model...")) open_model_dialog(s);
    if (ImGui::MenuItem("Use the default model", nullptr, false, !s.default_dir.empty())) s.session.load_model(s.default_dir);
    ImGui::Separator();
    if (ImGui::MenuItem("Remove imported files")) {
        s.session.samples().replace(SampleOrigin::kImported, {});
        s.session.fit_timeline();
    }
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) s.window->request_close();
}

void draw_view_menu(GuiState& s) {
    SceneOptions& o = s.view.options;
    bool row = o.layout == SceneLayout::kRow;
    if (ImGui::MenuItem("Samples in a row", "R", &row)) toggle_row_layout(s);
    bool follow = s.view.camera.mode == CameraMode::kFollow;
    if (ImGui::MenuItem("Follow the root", "F", &follow)) set_follow(s, follow);
    ImGui::MenuItem("Foot contacts", "C", &o.foot_contact);
    bool clean = s.view.clean_feet;
    if (ImGui::MenuItem("Clean feet (lock planted feet)", nullptr, &clean)) set_clean_feet(s, clean);
    ImGui::MenuItem("Trajectories", "T", &o.trajectory);
    ImGui::MenuItem("Ground grid", nullptr, &o.grid);
    ImGui::MenuItem("Labels", nullptr, &o.labels);
    ImGui::Separator();
    if (ImGui::MenuItem("Camera: frame all", "1")) set_camera_preset(s, CameraMode::kAuto);
    if (ImGui::MenuItem("Camera: front", "2")) set_camera_preset(s, CameraMode::kFront);
    if (ImGui::MenuItem("Camera: side", "3")) set_camera_preset(s, CameraMode::kSide);
    if (ImGui::MenuItem("Camera: top", "4")) set_camera_preset(s, CameraMode::kTop);
}

void draw_help_menu(GuiState& s) {
    ImGui::TextUnformatted(
        "Enter        generate (in the prompt box)\n"
        "Space        play / pause\n"
        "Left/Right   previous / next frame (Shift: 10)\n"
        "Home/End     first / last frame\n"
        "+ / -        playback speed\n"
        "L            loop on/off\n"
        "R            samples overlaid / in a row\n"
        "F            follow the root\n"
        "C / T        foot contacts / trajectories\n"
        "1 2 3 4      camera: frame all, front, side, top\n"
        "G            generate again with a new seed\n"
        "Mouse        left drag: orbit, right/middle drag: pan,\n"
        "             wheel: zoom, double click: frame all\n"
        "Ctrl+O / Ctrl+E / F12   import / export / snapshot\n"
        "Drop BVH/NPY files on the window to import them");
    ImGui::Separator();
    ImGui::TextDisabled("OpenGL: %s", s.gl_renderer.c_str());
}

}  // namespace

void draw_menu_bar(GuiState& s) {
    if (!ImGui::BeginMainMenuBar()) return;
    if (ImGui::BeginMenu("File")) {
        draw_file_menu(s);
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
        draw_view_menu(s);
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Help")) {
        draw_help_menu(s);
        ImGui::EndMenu();
    }
    // Right side of the bar: frame time, as a tool's status rather than a debug overlay.
    if (s.show_timings()) {
        const std::string t = format("%.1f ms/frame", s.frame_ms);
        ImGui::SameLine(ImGui::GetWindowWidth() - ImGui::CalcTextSize(t.c_str()).x - 16);
        ImGui::TextDisabled("%s", t.c_str());
    }
    ImGui::EndMainMenuBar();
}

}  // namespace tv
