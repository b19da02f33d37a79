// widgets.h: what the panels share of Dear ImGui: the window's style and colours and a few small
// widgets.
#pragma once

#include <string>

#include <glm/vec3.hpp>
#include <imgui.h>

namespace tv {

// Neutral greys with one blue accent: the viewport's light stage stays the brightest thing.
void apply_style();

extern const ImVec4 kErrorColour;
extern const ImVec4 kWarnColour;
extern const ImVec4 kDimColour;
extern const ImVec4 kOkColour;

ImVec4 to_imvec(const glm::vec3& c, float alpha = 1.0f);
// Text wrapped at the panel's edge, in a colour.
void wrapped_text(const ImVec4& colour, const std::string& text);
bool key_pressed(ImGuiKey key, bool repeat = true);

}  // namespace tv
