// viewport_panel.cpp: the 3D viewport (see panels.h): its toolbar, the picture (rendered into a
// texture only when something in it changed), the overlays and the mouse camera.
#include <glad/gl.h>

#include <algorithm>

#include "app/gui/panels.h"
#include "app/gui/widgets.h"
#include "motion/format.h"

namespace tv {
namespace {

// The samples as the renderer's scene: motions prepared once per sample (and again only when the
// sample set changed), in list order, so motion i has the list's colour i.
Scene build_scene(GuiState& s) {
    ViewportState& v = s.view;
    const SampleSet& samples = s.session.samples();
    if (v.prepared_version != samples.version()) {
        std::map<int, SceneMotion> next;
        for (const Sample& m : samples.all()) {
            auto it = v.prepared.find(m.id);
            if (it != v.prepared.end()) next.emplace(m.id, std::move(it->second));
            else if (m.motion.frames() > 0) next.emplace(m.id, prepare_scene_motion(s.shown_motion(m.motion)));
        }
        v.prepared = std::move(next);
        v.prepared_version = samples.version();
    }
    Scene scene;
    scene.options = v.options;
    const bool several = samples.visible_indices().size() > 1;
    for (const Sample& m : samples.all()) {
        auto it = v.prepared.find(m.id);
        if (it == v.prepared.end()) continue;
        SceneMotion sm = it->second;
        sm.visible = m.visible;
        // Several bodies carry their list label; one is named by the prompt overlay.
        sm.label = several ? m.motion.label : "";
        scene.motions.push_back(std::move(sm));
    }
    assign_default_tints(scene);
    // The frame index, not the raw clock, so the renderer's rounding shows exactly frame().
    scene.time = s.session.timeline().frame() / static_cast<double>(kTemosFps);
    return scene;
}

// Everything the 3D picture depends on, flattened.
std::vector<float> viewport_signature(const GuiState& s, int w, int h) {
    const Camera& c = s.view.camera;
    const SceneOptions& o = s.view.options;
    return {static_cast<float>(w), static_cast<float>(h), static_cast<float>(s.session.timeline().frame()),
            static_cast<float>(s.session.samples().version()), static_cast<float>(c.mode), c.azimuth_deg, c.elevation_deg,
            c.distance, c.target.x, c.target.y, c.target.z, static_cast<float>(c.auto_target), c.fov_y_deg,
            static_cast<float>(o.layout), static_cast<float>(o.foot_contact), static_cast<float>(o.trajectory),
            static_cast<float>(o.grid), static_cast<float>(o.labels)};
}

void draw_toolbar(GuiState& s) {
    SceneOptions& o = s.view.options;
    bool row = o.layout == SceneLayout::kRow;
    if (ImGui::Checkbox("Row", &row)) toggle_row_layout(s);
    ImGui::SameLine();
    bool follow = s.view.camera.mode == CameraMode::kFollow;
    if (ImGui::Checkbox("Follow", &follow)) set_follow(s, follow);
    ImGui::SameLine();
    ImGui::Checkbox("Contacts", &o.foot_contact);
    ImGui::SameLine();
    bool clean = s.view.clean_feet;
    if (ImGui::Checkbox("Clean feet", &clean)) set_clean_feet(s, clean);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Lock planted feet in place (two-bone IK on the legs); shown and exported.\n"
                          "Off: the raw model output.");
    ImGui::SameLine();
    ImGui::Checkbox("Paths", &o.trajectory);
    ImGui::SameLine(0, 18);
    const struct {
        const char* name;
        CameraMode mode;
    } presets[] = {{"All", CameraMode::kAuto}, {"Front", CameraMode::kFront}, {"Side", CameraMode::kSide}, {"Top", CameraMode::kTop}};
    for (const auto& p : presets) {
        const bool active = s.view.camera.mode == p.mode;
        if (active) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyle().Colors[ImGuiCol_ButtonActive]);
        if (ImGui::SmallButton(p.name)) set_camera_preset(s, p.mode);
        if (active) ImGui::PopStyleColor();
        ImGui::SameLine();
    }
    ImGui::NewLine();
}

// Overlays: what is shown, what is running.
void draw_overlays(GuiState& s, const ImVec2& origin, const ImVec2& size) {
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImU32 ink = IM_COL32(40, 42, 48, 255);
    const ModelInfo& model = s.session.model();
    const WorkerStatus st = s.session.status();
    const bool empty = s.session.samples().empty();
    if (empty) {
        const char* hint = model.ready                  ? "Type a sentence on the left and press Enter"
                           : !model.load_error.empty() ? "The model could not be loaded (see the message below): File > Load model..."
                           : st.busy && st.lane == Lane::kModel ? "Loading the model..."
                                                                : "No model loaded: File > Load model... (or drop a BVH/NPY file here)";
        const ImVec2 ts = ImGui::CalcTextSize(hint);
        dl->AddText(ImVec2(origin.x + (size.x - ts.x) * 0.5f, origin.y + size.y * 0.42f), ink, hint);
    } else if (!s.last_generated_text.empty()) {
        dl->AddText(ImVec2(origin.x + 10, origin.y + 8), ink, ("\"" + s.last_generated_text + "\"").c_str());
    }
    if (ImGui::IsItemHovered() && !empty) {
        const char* help = "drag: orbit   right drag: pan   wheel: zoom   double click: frame all";
        const ImVec2 ts = ImGui::CalcTextSize(help);
        dl->AddText(ImVec2(origin.x + size.x - ts.x - 10, origin.y + size.y - ts.y - 8), IM_COL32(90, 92, 100, 255), help);
    }
    if (st.busy && st.lane != Lane::kTokens) {
        const std::string t = st.label + (st.status.empty() ? "" : ": " + st.status) +
                              (s.show_timings() ? format("  %.1f s", st.seconds) : std::string());
        const ImVec2 ts = ImGui::CalcTextSize(t.c_str());
        const ImVec2 p(origin.x + size.x - ts.x - 14, origin.y + 8);
        dl->AddRectFilled(ImVec2(p.x - 6, p.y - 3), ImVec2(p.x + ts.x + 6, p.y + ts.y + 3), IM_COL32(30, 32, 38, 200), 3);
        dl->AddText(p, IM_COL32(235, 235, 240, 255), t.c_str());
    }
}

// A drag or the wheel starts from the camera the renderer resolved (an automatic framing becomes
// a manual one where the user grabbed it), keeping "follow the root" on.
Camera grabbed_camera(const ViewportState& v) {
    Camera c = v.shown_camera;
    if (v.camera.mode == CameraMode::kFollow) c.mode = CameraMode::kFollow;
    return c;
}

void handle_mouse(GuiState& s, const ImVec2& size) {
    if (!ImGui::IsItemHovered()) return;
    ViewportState& v = s.view;
    ImGuiIO& io = ImGui::GetIO();
    if (ImGui::IsMouseDoubleClicked(0)) {
        set_camera_preset(s, CameraMode::kAuto);
        return;
    }
    if (ImGui::IsMouseDragging(0) || ImGui::IsMouseDragging(1) || ImGui::IsMouseDragging(2)) {
        const ImVec2 d = io.MouseDelta;
        if (d.x != 0 || d.y != 0) {
            v.camera = grabbed_camera(v);
            if (ImGui::IsMouseDragging(0) && !io.KeyShift) camera_orbit(v.camera, d.x, d.y);
            else camera_pan(v.camera, d.x, d.y, size.y);
        }
    }
    if (io.MouseWheel != 0) {
        v.camera = grabbed_camera(v);
        camera_zoom(v.camera, io.MouseWheel);
    }
}

void render_picture(GuiState& s, int w, int h) {
    ViewportState& v = s.view;
    Scene scene = build_scene(s);
    v.target.bind(w, h);
    const double r0 = s.bench ? (glFinish(), now_seconds()) : 0.0;
    try {
        if (!s.session.samples().visible_indices().empty()) {
            v.shown_camera = v.renderer->render(scene, v.camera, w, h);
        } else {
            // The empty stage: the same ground and background, no bodies.
            Scene empty;
            empty.options = v.options;
            v.shown_camera = v.renderer->render(empty, v.camera, w, h);
        }
    } catch (const std::exception& e) {
        s.set_error(std::string("render: ") + e.what());
    }
    if (s.bench && !s.session.samples().empty()) {
        glFinish();
        s.figures.viewport_ms.push_back((now_seconds() - r0) * 1000.0);
    }
    ViewportTarget::unbind();
}

}  // namespace

void set_follow(GuiState& s, bool on) {
    if (on) {
        s.view.camera = s.view.shown_camera;
        s.view.camera.mode = CameraMode::kFollow;
    } else {
        s.view.camera.mode = CameraMode::kAuto;
    }
}

void set_camera_preset(GuiState& s, CameraMode mode) {
    s.view.camera = Camera{};
    s.view.camera.mode = mode;
}

void set_clean_feet(GuiState& s, bool on) {
    s.view.clean_feet = on;
    s.view.prepared.clear();
    s.session.samples().touch();
}

void toggle_row_layout(GuiState& s) {
    SceneOptions& o = s.view.options;
    o.layout = o.layout == SceneLayout::kRow ? SceneLayout::kOverlay : SceneLayout::kRow;
}

void draw_viewport(GuiState& s) {
    ViewportState& v = s.view;
    draw_toolbar(s);
    ImVec2 size = ImGui::GetContentRegionAvail();
    size.x = std::max(size.x, 16.0f);
    size.y = std::max(size.y, 16.0f);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    v.origin = origin;
    v.size = size;
    const int w = static_cast<int>(size.x), h = static_cast<int>(size.y);
    const std::vector<float> signature = viewport_signature(s, w, h);
    if (signature != v.drawn_signature || v.target.width() != w || v.target.height() != h) {
        v.drawn_signature = signature;
        v.drew_3d = true;
        render_picture(s, w, h);
    }
    ImGui::Image(v.target.texture_id(), size, ImVec2(0, 1), ImVec2(1, 0));
    handle_mouse(s, size);
    draw_overlays(s, origin, size);
}

}  // namespace tv
