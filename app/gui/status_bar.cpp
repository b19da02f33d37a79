// status_bar.cpp: the line at the bottom of the window (see panels.h): an error (click to dismiss),
// else what the worker runs, else the last message, else what is loaded.
#include "app/gui/panels.h"
#include "app/gui/widgets.h"
#include "motion/format.h"

namespace tv {

void draw_status_bar(GuiState& s, const ImVec2& pos, const ImVec2& size) {
    ImGui::SetNextWindowPos(pos);
    ImGui::SetNextWindowSize(size);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(10, 3));
    ImGui::Begin("##status", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                     ImGuiWindowFlags_NoBringToFrontOnFocus);
    const WorkerStatus st = s.session.status();
    // Scripts keep messages until replaced, so a screenshot does not depend on how fast it ran.
    const double now = s.scripted ? 0.0 : now_seconds();
    if (!s.error_message.empty() && now - s.error_time < 20.0) {
        ImGui::TextColored(kErrorColour, "%s", s.error_message.c_str());
        if (ImGui::IsItemClicked()) s.error_message.clear();
    } else if (st.busy) {
        ImGui::TextColored(kWarnColour, "%s%s", st.label.c_str(), st.queued ? format(" (+%d queued)", st.queued).c_str() : "");
    } else if (!s.info_message.empty() && now - s.info_time < 8.0) {
        ImGui::TextColored(kOkColour, "%s", s.info_message.c_str());
    } else {
        const int n = s.session.samples().size();
        const ModelInfo& model = s.session.model();
        ImGui::TextDisabled("%d motion%s  |  %s", n, n == 1 ? "" : "s", model.ready ? (model.kind + " model").c_str() : "no model");
    }
    if (s.show_timings() && s.last_enter_to_frame_ms >= 0) {
        const std::string t = format("Enter to frame: %.0f ms", s.last_enter_to_frame_ms);
        ImGui::SameLine(size.x - ImGui::CalcTextSize(t.c_str()).x - 12);
        ImGui::TextDisabled("%s", t.c_str());
    }
    ImGui::End();
    ImGui::PopStyleVar();
}

}  // namespace tv
