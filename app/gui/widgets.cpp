// widgets.cpp: see widgets.h.
#include "app/gui/widgets.h"

namespace tv {

void apply_style() {
    ImGui::StyleColorsDark();
    ImGuiStyle& s = ImGui::GetStyle();
    s.WindowRounding = 0;
    s.FrameRounding = 3;
    s.GrabRounding = 3;
    s.TabRounding = 3;
    s.WindowBorderSize = 0;
    s.FrameBorderSize = 0;
    s.WindowPadding = ImVec2(10, 8);
    s.FramePadding = ImVec2(6, 4);
    s.ItemSpacing = ImVec2(8, 6);
    s.ScrollbarSize = 12;
    ImVec4* c = s.Colors;
    c[ImGuiCol_WindowBg] = ImVec4(0.13f, 0.135f, 0.145f, 1);
    c[ImGuiCol_ChildBg] = ImVec4(0.11f, 0.115f, 0.125f, 1);
    c[ImGuiCol_PopupBg] = ImVec4(0.15f, 0.155f, 0.165f, 0.98f);
    c[ImGuiCol_MenuBarBg] = ImVec4(0.10f, 0.105f, 0.115f, 1);
    c[ImGuiCol_FrameBg] = ImVec4(0.20f, 0.21f, 0.225f, 1);
    c[ImGuiCol_FrameBgHovered] = ImVec4(0.26f, 0.27f, 0.29f, 1);
    c[ImGuiCol_FrameBgActive] = ImVec4(0.29f, 0.31f, 0.34f, 1);
    c[ImGuiCol_TitleBg] = c[ImGuiCol_TitleBgActive] = ImVec4(0.10f, 0.105f, 0.115f, 1);
    c[ImGuiCol_Header] = ImVec4(0.22f, 0.24f, 0.27f, 1);
    c[ImGuiCol_HeaderHovered] = ImVec4(0.26f, 0.36f, 0.50f, 1);
    c[ImGuiCol_HeaderActive] = ImVec4(0.24f, 0.42f, 0.64f, 1);
    c[ImGuiCol_Button] = ImVec4(0.22f, 0.235f, 0.255f, 1);
    c[ImGuiCol_ButtonHovered] = ImVec4(0.27f, 0.38f, 0.53f, 1);
    c[ImGuiCol_ButtonActive] = ImVec4(0.22f, 0.45f, 0.72f, 1);
    c[ImGuiCol_SliderGrab] = ImVec4(0.36f, 0.58f, 0.88f, 1);
    c[ImGuiCol_SliderGrabActive] = ImVec4(0.45f, 0.66f, 0.95f, 1);
    c[ImGuiCol_CheckMark] = ImVec4(0.45f, 0.68f, 0.98f, 1);
    c[ImGuiCol_Tab] = ImVec4(0.17f, 0.18f, 0.195f, 1);
    c[ImGuiCol_TabHovered] = ImVec4(0.27f, 0.38f, 0.53f, 1);
    c[ImGuiCol_TabActive] = ImVec4(0.24f, 0.33f, 0.46f, 1);
    c[ImGuiCol_Separator] = ImVec4(0.24f, 0.25f, 0.27f, 1);
    c[ImGuiCol_PlotHistogram] = ImVec4(0.36f, 0.58f, 0.88f, 1);
}

const ImVec4 kErrorColour(0.95f, 0.38f, 0.35f, 1);
const ImVec4 kWarnColour(0.95f, 0.70f, 0.30f, 1);
const ImVec4 kDimColour(0.60f, 0.62f, 0.66f, 1);
const ImVec4 kOkColour(0.45f, 0.80f, 0.50f, 1);

ImVec4 to_imvec(const glm::vec3& c, float alpha) { return ImVec4(c.r, c.g, c.b, alpha); }

void wrapped_text(const ImVec4& colour, const std::string& text) {
    ImGui::PushStyleColor(ImGuiCol_Text, colour);
    ImGui::TextWrapped("%s", text.c_str());
    ImGui::PopStyleColor();
}

bool key_pressed(ImGuiKey key, bool repeat) { return ImGui::IsKeyPressed(ImGui::GetKeyIndex(key), repeat); }

}  // namespace tv
