// timeline_panel.cpp: the timeline under the viewport (see panels.h): first, previous, play,
// next, last, the scrubber with its readout, the playback speed and looping.
#include <algorithm>

#include "app/gui/panels.h"
#include "motion/format.h"

namespace tv {
namespace {

void draw_timeline_controls(Timeline& timeline) {
    const float bw = 30;
    if (ImGui::Button("|<", ImVec2(bw, 0))) timeline.set_frame(0);
    ImGui::SameLine(0, 3);
    if (ImGui::Button("<", ImVec2(bw, 0))) timeline.step(-1);
    ImGui::SameLine(0, 3);
    if (ImGui::Button(timeline.playing() ? "Pause" : "Play", ImVec2(52, 0))) timeline.toggle_play();
    ImGui::SameLine(0, 3);
    if (ImGui::Button(">", ImVec2(bw, 0))) timeline.step(1);
    ImGui::SameLine(0, 3);
    if (ImGui::Button(">|", ImVec2(bw, 0))) timeline.set_frame(timeline.frames() - 1);
    ImGui::SameLine();
    const std::string readout = format("%d/%d  %.2f s", timeline.frame(), std::max(timeline.frames() - 1, 0),
                                       timeline.frame() / kTemosFps);
    const ImGuiStyle& style = ImGui::GetStyle();
    const float readout_w = ImGui::CalcTextSize("000/000  00.00 s").x;
    const float right_w = readout_w + 64 + ImGui::GetFrameHeight() + ImGui::CalcTextSize("Loop").x + 4 * style.ItemSpacing.x +
                          style.ItemInnerSpacing.x;
    ImGui::SetNextItemWidth(std::max(ImGui::GetContentRegionAvail().x - right_w, 60.0f));
    int f = timeline.frame();
    if (ImGui::SliderInt("##scrub", &f, 0, std::max(timeline.frames() - 1, 0), "")) timeline.set_frame(f);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("frame %d of %d, %.2f s of %.2f s (12.5 fps)", timeline.frame(), timeline.frames(),
                          timeline.frame() / kTemosFps, timeline.duration());
    ImGui::SameLine();
    const float x0 = ImGui::GetCursorPosX();
    ImGui::TextUnformatted(readout.c_str());
    ImGui::SameLine(x0 + readout_w + style.ItemSpacing.x);
    ImGui::SetNextItemWidth(64);
    const std::string sp = format("x%g", timeline.speed());
    if (ImGui::BeginCombo("##speed", sp.c_str())) {
        for (float speed : Timeline::kSpeeds)
            if (ImGui::Selectable(format("x%g", speed).c_str(), speed == timeline.speed())) timeline.set_speed(speed);
        ImGui::EndCombo();
    }
    ImGui::SameLine();
    bool loop = timeline.loop();
    if (ImGui::Checkbox("Loop", &loop)) timeline.set_loop(loop);
}

}  // namespace

void draw_timeline(GuiState& s) {
    Timeline& timeline = s.session.timeline();
    ImGui::BeginDisabled(timeline.frames() == 0);
    draw_timeline_controls(timeline);
    ImGui::EndDisabled();
}

}  // namespace tv
