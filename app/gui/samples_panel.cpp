// samples_panel.cpp: the list of motions on screen (see panels.h): each one's colour and
// visibility, a click to show it alone, its seed, whether export takes it, and removal.
#include "app/gui/panels.h"
#include "app/gui/widgets.h"

namespace tv {

void draw_samples_panel(GuiState& s) {
    SampleSet& samples = s.session.samples();
    if (samples.empty()) {
        ImGui::TextDisabled("No motions yet: generate, or File > Import.");
        return;
    }
    int remove = -1;
    const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_ScrollY;
    if (ImGui::BeginTable("##samples", 5, flags, ImVec2(0, ImGui::GetContentRegionAvail().y - 4))) {
        ImGui::TableSetupScrollFreeze(0, 1);
        ImGui::TableSetupColumn("Show");
        ImGui::TableSetupColumn("Sample", ImGuiTableColumnFlags_WidthStretch);
        ImGui::TableSetupColumn("Seed");
        ImGui::TableSetupColumn("Export");
        ImGui::TableSetupColumn("");
        ImGui::TableHeadersRow();
        for (int i = 0; i < samples.size(); ++i) {
            Sample& m = samples[i];
            ImGui::PushID(m.id);
            ImGui::TableNextRow();
            ImGui::TableSetColumnIndex(0);
            ImGui::ColorButton("##c", to_imvec(palette_color(i)), ImGuiColorEditFlags_NoTooltip, ImVec2(14, 14));
            ImGui::SameLine(0, 4);
            if (ImGui::Checkbox("##v", &m.visible)) {
                samples.touch();
                s.session.fit_timeline();
            }
            ImGui::TableSetColumnIndex(1);
            const std::string name = m.origin == SampleOrigin::kGenerated
                                         ? m.motion.label
                                         : m.motion.label + "  (" + sample_origin_name(m.origin) + ")";
            if (ImGui::Selectable(name.c_str(), false)) samples.toggle_solo(i);
            if (ImGui::IsItemHovered())
                ImGui::SetTooltip("%s\n%d frames (%.2f s)%s\nclick: show only this one (again: all)",
                                  m.motion.provenance.text.empty() ? m.motion.provenance.source.c_str() : m.motion.provenance.text.c_str(),
                                  m.motion.frames(), m.motion.duration_seconds(), m.latent.empty() ? "" : "\non the latent map");
            ImGui::TableSetColumnIndex(2);
            if (m.seed >= 0) ImGui::Text("%lld", m.seed);
            else ImGui::TextDisabled("-");
            ImGui::TableSetColumnIndex(3);
            ImGui::Checkbox("##sel", &m.selected);
            ImGui::TableSetColumnIndex(4);
            if (ImGui::SmallButton("x")) remove = i;
            ImGui::PopID();
        }
        ImGui::EndTable();
    }
    if (remove >= 0) {
        samples.remove(remove);
        s.session.fit_timeline();
    }
}

}  // namespace tv
