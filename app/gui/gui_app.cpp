// gui_app.cpp: the temos-viz window (see gui_app.h): start-up and shut-down, the layout of the
// panels, the keyboard shortcuts and the frame loop. The panels are in their own files
// (panels.h); the model, the samples and the timeline are the session's (app/session/session.h).
//
// What it optimises for: a sentence typed and a motion on screen with no perceptible wait, and
// a UI that never freezes or crashes whatever the model does. Model calls go to the session's
// worker thread; their results are applied at the start of a frame; every failure ends up as a
// message.
#include "app/gui/gui_app.h"

#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "app/gui/panels.h"
#include "app/gui/script_runner.h"
#include "app/gui/widgets.h"
#include "model/default_model.h"
#include "motion/file_io.h"
#include "motion/foot_cleanup.h"
#include "motion/format.h"

namespace fs = std::filesystem;

namespace tv {
namespace {

// Ctrl+C in the terminal (or a SIGTERM) closes the window the normal way, so settings are saved.
volatile std::sig_atomic_t g_stop_requested = 0;
void on_stop_signal(int) { g_stop_requested = 1; }

}  // namespace

double now_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void GuiState::set_error(const std::string& m) {
    error_message = m;
    error_time = scripted ? 0.0 : now_seconds();
    if (scripted) std::fprintf(stderr, "temos-viz (gui): %s\n", m.c_str());
}

void GuiState::set_info(const std::string& m) {
    info_message = m;
    info_time = scripted ? 0.0 : now_seconds();
}

Motion GuiState::shown_motion(const Motion& m) const { return view.clean_feet ? clean_feet(m) : m; }

struct GuiApp::Impl {
    GuiState s;
    std::optional<ScriptRunner> script;
    std::string ini_path;
    double last_frame_time = 0;

    explicit Impl(const GuiStart& start) : s(start) {}

    // The remembered settings, then the command line over them (a script starts from defaults).
    void restore_settings() {
        if (!s.scripted) {
            s.settings_folder = settings_dir();
            std::string err;
            s.settings = load_settings(s.settings_folder, &err);
            if (!err.empty()) s.set_error(err);
        }
        const GuiSettings& g = s.settings;
        const GuiStart& p = s.start;
        s.prompt = g.request;
        s.session.history() = g.history;
        s.view.options.layout = g.layout_row ? SceneLayout::kRow : SceneLayout::kOverlay;
        s.view.options.foot_contact = g.show_contacts;
        s.view.options.trajectory = g.show_trajectory;
        s.view.clean_feet = g.clean_feet;
        s.view.camera.mode = g.follow_root ? CameraMode::kFollow : CameraMode::kAuto;
        s.session.timeline().set_speed(g.speed);
        s.session.timeline().set_loop(g.loop);
        s.interp.a = {g.interp_a_file, g.interp_a};
        s.interp.b = {g.interp_b_file, g.interp_b};
        s.interp.spherical = g.interp_spherical;
        s.interp.shared_eps = g.interp_shared_eps;
        s.interp.strip_steps = g.strip_steps;
        if (!p.texts.empty()) s.prompt.text = p.texts[0];
        if (p.samples != 1 || s.scripted) s.prompt.samples = p.samples;
        if (p.seed != 0 || s.scripted) s.prompt.seed = p.seed;
        if (p.fact != 1.0 || s.scripted) s.prompt.fact = static_cast<float>(p.fact);
        if (p.mean) s.prompt.mean = true;
        if (p.duration_seconds > 0) s.prompt.duration_seconds = p.duration_seconds;
        if (s.scripted) {
            s.prompt.text.clear();
            s.prompt.duration_seconds = kTemosDefaultSeconds;
            s.session.timeline().pause();  // screenshots must not depend on how long a frame took
        }
    }

    void open_window() {
        WindowOptions wo;
        // A given size wins; otherwise the size the window had when it was last closed.
        wo.width = s.start.width > 0 ? s.start.width : s.settings.window_width;
        wo.height = s.start.height > 0 ? s.start.height : s.settings.window_height;
        wo.vsync = !s.bench;
        s.window = GlfwContext::open(wo);
        load_gl_functions(s.window->proc_loader());
        s.gl_renderer = gl_renderer_string();
        if (s.scripted) std::printf("gui-script: gl: %s\n", s.gl_renderer.c_str());
        s.view.renderer = std::make_unique<SceneRenderer>();

        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGuiIO& io = ImGui::GetIO();
        // No keyboard navigation: Space and the arrow keys belong to the timeline.
        if (s.scripted) {
            io.IniFilename = nullptr;  // a script never reads or writes the user's layout
        } else {
            std::error_code ec;
            fs::create_directories(s.settings_folder, ec);
            ini_path = s.settings_folder + "/imgui.ini";
            io.IniFilename = ini_path.c_str();
        }
        apply_style();
        ImGui_ImplGlfw_InitForOpenGL(s.window->window(), true);
        ImGui_ImplOpenGL3_Init("#version 330 core");
        s.window->set_drop_handler([this](const std::vector<std::string>& paths) {
            for (const std::string& p : paths) s.session.import_motion(p);
        });
    }

    // The model, the files and the requests of the command line.
    void start_requests() {
        const GuiStart& p = s.start;
        for (const std::string& f : p.motion_files) s.session.import_motion(f);
        s.default_dir = default_model_dir();
        // --model wins; then the model last loaded in the window, while it still exists.
        std::error_code ec;
        const bool remembered = !s.settings.model_dir.empty() && fs::exists(s.settings.model_dir + "/config.json", ec);
        std::string dir = !p.model_dir.empty() ? p.model_dir : remembered ? s.settings.model_dir : "";
        if (dir.empty()) dir = s.default_dir;
        if (dir.empty())
            s.set_error("no default model found: load a model bundle with File > Load model... (or start with --model DIR)");
        else
            s.session.load_model(dir);
        // `temos-viz --text "..."` opens the window with that prompt generated; `--interpolate A B`
        // fills the interpolation panel (each end a motion file when such a file exists).
        if (!s.scripted && p.interpolate.size() == 2) {
            s.interp.a = {fs::is_regular_file(p.interpolate[0], ec), p.interpolate[0]};
            s.interp.b = {fs::is_regular_file(p.interpolate[1], ec), p.interpolate[1]};
            interpolate_at_alpha(s);
        }
        if (!s.scripted && !p.texts.empty() && !dir.empty()) generate_from_prompt(s);
    }

    void init() {
        // A bad script fails before a window opens (exit 2, like any bad input).
        if (s.scripted) script.emplace(s, parse_gui_script(read_file(s.start.gui_script), s.start.gui_script), s.start.gui_script);
        restore_settings();
        open_window();
        start_requests();
        last_frame_time = now_seconds();
    }

    void save() {
        if (s.scripted) return;
        GuiSettings& g = s.settings;
        g.request = s.prompt;
        g.history = s.session.history();
        g.layout_row = s.view.options.layout == SceneLayout::kRow;
        g.show_contacts = s.view.options.foot_contact;
        g.clean_feet = s.view.clean_feet;
        g.show_trajectory = s.view.options.trajectory;
        g.follow_root = s.view.camera.mode == CameraMode::kFollow;
        g.speed = s.session.timeline().speed();
        g.loop = s.session.timeline().loop();
        g.interp_a = s.interp.a.value;
        g.interp_a_file = s.interp.a.is_file;
        g.interp_b = s.interp.b.value;
        g.interp_b_file = s.interp.b.is_file;
        g.interp_spherical = s.interp.spherical;
        g.interp_shared_eps = s.interp.shared_eps;
        g.strip_steps = s.interp.strip_steps;
        g.last_dir = s.dialog.dir().empty() ? g.last_dir : s.dialog.dir();
        s.window->window_size(&g.window_width, &g.window_height);
        try {
            save_settings(s.settings_folder, g);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "temos-viz: could not save settings: %s\n", e.what());
        }
    }

    void shutdown() {
        save();
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
        s.view.renderer.reset();
    }

    // What the window does about a finished request, after the session applied it.
    void on_event(const SessionEvent& e) {
        using Kind = SessionEvent::Kind;
        switch (e.kind) {
        case Kind::kModelLoaded: {
            const std::string& dir = s.session.model().dir;
            if (!s.scripted && dir != s.default_dir) s.settings.model_dir = dir;
            s.set_info(e.message);
            s.window->set_title("temos-viz - " + (dir == s.default_dir ? std::string("default model") : dir));
            break;
        }
        case Kind::kGenerated: s.awaiting_first_frame = true; break;
        case Kind::kInterpolated:
            s.interp.requested_alpha = -1;
            // A strip is read as a row of its own.
            if (e.motions > 1) s.view.options.layout = SceneLayout::kRow;
            s.interp.status = s.show_timings() && !e.cached ? e.message + format(" in %.0f ms", e.seconds * 1000.0) : e.message;
            break;
        case Kind::kImported:
        case Kind::kExported: s.set_info(e.message); break;
        case Kind::kFailed:
            if (e.lane == Lane::kInterpolation) s.interp.requested_alpha = -1;
            s.set_error(e.message);
            if (script) script->fail_on_error();
            break;
        case Kind::kDecoded:
        case Kind::kTokens: break;
        }
        if (script) script->on_event(e);
    }

    void draw_panels() {
        const ImGuiViewport* vp = ImGui::GetMainViewport();
        const ImVec2 wp = vp->WorkPos, ws = vp->WorkSize;
        const float status_h = ImGui::GetFrameHeight() + 2;
        const float left_w = std::clamp(ws.x * 0.24f, 290.0f, 420.0f);
        const float right_w = std::clamp(ws.x * 0.23f, 280.0f, 400.0f);
        const float timeline_h = ImGui::GetFrameHeightWithSpacing() + 16;
        const float body_h = ws.y - status_h;
        const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                       ImGuiWindowFlags_NoBringToFrontOnFocus;
        auto panel = [&](const char* name, ImVec2 pos, ImVec2 size, ImGuiWindowFlags extra, void (*draw)(GuiState&)) {
            ImGui::SetNextWindowPos(pos);
            ImGui::SetNextWindowSize(size);
            ImGui::Begin(name, nullptr, fixed | extra);
            draw(s);
            ImGui::End();
        };

        // Left: prompt above, sample list below.
        const float prompt_h = std::max(body_h * 0.62f, std::min(440.0f, body_h - 120));
        panel("Prompt", wp, ImVec2(left_w, prompt_h), 0, draw_prompt_panel);
        panel("Samples", ImVec2(wp.x, wp.y + prompt_h), ImVec2(left_w, body_h - prompt_h), 0, draw_samples_panel);

        // Centre: viewport and timeline.
        const float cx = wp.x + left_w, cw = ws.x - left_w - right_w;
        ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(4, 4));
        panel("Viewport", ImVec2(cx, wp.y), ImVec2(cw, body_h - timeline_h),
              ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse, draw_viewport);
        ImGui::PopStyleVar();
        panel("Timeline", ImVec2(cx, wp.y + body_h - timeline_h), ImVec2(cw, timeline_h),
              ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar, draw_timeline);

        // Right: interpolation above, latent map below.
        const float interp_h = std::min(250.0f, body_h * 0.45f);
        panel("Interpolation", ImVec2(wp.x + ws.x - right_w, wp.y), ImVec2(right_w, interp_h), 0, draw_interpolation_panel);
        panel("Latent map", ImVec2(wp.x + ws.x - right_w, wp.y + interp_h), ImVec2(right_w, body_h - interp_h),
              ImGuiWindowFlags_NoScrollbar, draw_latent_map);

        draw_status_bar(s, ImVec2(wp.x, wp.y + body_h), ImVec2(ws.x, status_h));
    }

    void handle_shortcuts() {
        ImGuiIO& io = ImGui::GetIO();
        if (s.dialog.is_open()) return;
        if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_O, false)) open_import_dialog(s);
        if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_E, false)) open_export_dialog(s);
        if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Q, false)) s.window->request_close();
        if (ImGui::IsKeyPressed(GLFW_KEY_F12, false)) open_snapshot_dialog(s);
        if (io.WantTextInput) return;  // typing in a text box: letters are text, not commands
        Timeline& timeline = s.session.timeline();
        if (key_pressed(ImGuiKey_Space, false)) timeline.toggle_play();
        const int big = io.KeyShift ? 10 : 1;
        if (key_pressed(ImGuiKey_LeftArrow)) timeline.step(-big);
        if (key_pressed(ImGuiKey_RightArrow)) timeline.step(big);
        if (key_pressed(ImGuiKey_Home, false)) timeline.set_frame(0);
        if (key_pressed(ImGuiKey_End, false)) timeline.set_frame(timeline.frames() - 1);
        if (io.KeyCtrl) return;
        SceneOptions& o = s.view.options;
        if (ImGui::IsKeyPressed(GLFW_KEY_EQUAL) || ImGui::IsKeyPressed(GLFW_KEY_KP_ADD)) timeline.speed_up();
        if (ImGui::IsKeyPressed(GLFW_KEY_MINUS) || ImGui::IsKeyPressed(GLFW_KEY_KP_SUBTRACT)) timeline.speed_down();
        if (ImGui::IsKeyPressed(GLFW_KEY_L, false)) timeline.set_loop(!timeline.loop());
        if (ImGui::IsKeyPressed(GLFW_KEY_R, false)) toggle_row_layout(s);
        if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) set_follow(s, s.view.camera.mode != CameraMode::kFollow);
        if (ImGui::IsKeyPressed(GLFW_KEY_C, false)) o.foot_contact = !o.foot_contact;
        if (ImGui::IsKeyPressed(GLFW_KEY_T, false)) o.trajectory = !o.trajectory;
        if (ImGui::IsKeyPressed(GLFW_KEY_1, false)) set_camera_preset(s, CameraMode::kAuto);
        if (ImGui::IsKeyPressed(GLFW_KEY_2, false)) set_camera_preset(s, CameraMode::kFront);
        if (ImGui::IsKeyPressed(GLFW_KEY_3, false)) set_camera_preset(s, CameraMode::kSide);
        if (ImGui::IsKeyPressed(GLFW_KEY_4, false)) set_camera_preset(s, CameraMode::kTop);
        if (ImGui::IsKeyPressed(GLFW_KEY_G, false) && !s.prompt.text.empty()) {
            roll_seed(s);
            generate_from_prompt(s);
        }
    }

    void record_frame_time(double t0, double t1) {
        s.frame_ms = 0.9 * s.frame_ms + 0.1 * (t1 - t0) * 1000.0;
        const WorkerStatus st = s.session.status();
        if (s.bench && !s.session.samples().empty()) {
            if (st.busy && st.lane == Lane::kGenerate) s.figures.busy_ms.push_back((t1 - t0) * 1000.0);
            else if (!st.busy && !s.awaiting_first_frame) s.figures.idle_ms.push_back((t1 - t0) * 1000.0);
            if (!s.view.drew_3d) s.figures.reuse_ms.push_back((t1 - t0) * 1000.0);
        }
        if (s.awaiting_first_frame) {
            s.awaiting_first_frame = false;
            s.last_enter_to_frame_ms = (t1 - s.generate_submitted_at) * 1000.0;
            s.figures.enter_to_frame_ms.push_back(s.last_enter_to_frame_ms);
        }
    }

    void frame() {
        const double t0 = now_seconds();
        s.view.drew_3d = false;
        const double dt = std::min(t0 - last_frame_time, 0.25);  // a stall must not jump the clock far
        last_frame_time = t0;
        for (const SessionEvent& e : s.session.poll()) on_event(e);
        if (script) script->tick();
        if (s.session.timeline().frames() != s.session.samples().max_visible_frames()) s.session.fit_timeline();
        s.session.timeline().advance(dt);

        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        handle_shortcuts();
        draw_menu_bar(s);
        draw_panels();
        handle_dialog(s);
        ImGui::Render();

        int fw = 0, fh = 0;
        s.window->framebuffer_size(&fw, &fh);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glViewport(0, 0, fw, fh);
        glClearColor(0.10f, 0.105f, 0.115f, 1);
        glClear(GL_COLOR_BUFFER_BIT);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        if (script) script->take_pending_screenshot();
        s.window->swap_buffers();
        if (s.bench) glFinish();  // measured frame time includes the GPU's work (llvmpipe renders on the CPU)
        record_frame_time(t0, now_seconds());
    }

    int run() {
        std::signal(SIGINT, on_stop_signal);
        std::signal(SIGTERM, on_stop_signal);
        while (!s.window->should_close()) {
            if (g_stop_requested) {
                s.window->request_close();
                break;
            }
            // An idle window sleeps until input (or 100 ms, to pick up worker results); playback,
            // a busy worker and scripts redraw continuously.
            const bool animate = script || s.session.timeline().playing() || !s.session.idle() || s.awaiting_first_frame;
            s.window->wait_events(animate ? 0.0 : 0.1);
            frame();
        }
        if (script) std::printf("gui-script: samples on screen: %d\n", static_cast<int>(s.session.samples().visible_indices().size()));
        if (script && s.bench) script->print_bench();
        shutdown();
        return script && script->failed() ? 1 : 0;
    }
};

GuiApp::GuiApp(const GuiStart& start) : impl_(std::make_unique<Impl>(start)) { impl_->init(); }

GuiApp::~GuiApp() = default;

int GuiApp::run() { return impl_->run(); }

}  // namespace tv
