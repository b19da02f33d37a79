// interpolation_panel.cpp: interpolation in latent space (see panels.h): two ends (each a sentence
// or a motion file), the alpha slider decoded live, linear or spherical paths between the means or
// between samples with one shared eps, and a strip of K alphas decoded in one batch.
#include <filesystem>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/gui/panels.h"
#include "motion/error.h"
#include "motion/format.h"

namespace tv {
namespace {

// Everything besides the ends that decides the motion; seed, fact and duration come from the
// prompt panel. InputError for a duration out of range.
InterpolationOptions interpolation_options(const GuiState& s) {
    InterpolationOptions o;
    o.spherical = s.interp.spherical;
    o.use_mean = !s.interp.shared_eps;
    o.seed = s.prompt.seed;
    o.fact = s.prompt.fact;
    o.frames = duration_frames(s.prompt.duration_seconds, false, "duration");
    return o;
}

bool interpolation_ready(GuiState& s) {
    if (endpoint_empty(s.interp.a.endpoint()) || endpoint_empty(s.interp.b.endpoint())) {
        s.interp.status = "give both ends (a sentence or a motion file)";
        return false;
    }
    if (!s.session.has_model_or_loading()) {
        s.interp.status = "no model loaded";
        return false;
    }
    return true;
}

void request(GuiState& s, std::vector<double> alphas) {
    InterpolateRequest r;
    r.a = s.interp.a.endpoint();
    r.b = s.interp.b.endpoint();
    r.alphas = std::move(alphas);
    try {
        r.options = interpolation_options(s);
    } catch (const InputError& e) {
        s.interp.status = e.what();
        s.interp.requested_alpha = -1;
        return;
    }
    s.session.interpolate(r);
}

// A labelled row of two radio buttons; returns whether the second is chosen.
bool radio_pair(const char* label, const char* first, const char* second, bool second_chosen, const char* second_tooltip) {
    int choice = second_chosen;
    ImGui::AlignTextToFramePadding();
    ImGui::TextDisabled("%s", label);
    ImGui::SameLine(60);
    ImGui::RadioButton(first, &choice, 0);
    ImGui::SameLine();
    ImGui::RadioButton(second, &choice, 1);
    if (second_tooltip && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", second_tooltip);
    return choice == 1;
}

void draw_endpoint(GuiState& s, const char* name, EndpointField& e, const char* purpose) {
    ImGui::PushID(name);
    ImGui::AlignTextToFramePadding();
    ImGui::Text("%s", name);
    ImGui::SameLine(24);
    if (e.is_file) {
        ImGui::SetNextItemWidth(-76);
        std::string shown = std::filesystem::path(e.value).filename().string();
        ImGui::InputText("##file", &shown, ImGuiInputTextFlags_ReadOnly);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", e.value.c_str());
        ImGui::SameLine(0, 3);
        if (ImGui::Button("...", ImVec2(26, 0)))
            s.dialog.open_file(purpose, "Interpolation end: a motion file", s.settings.last_dir, kMotionFileTypes);
    } else {
        ImGui::SetNextItemWidth(-46);
        if (ImGui::InputTextWithHint("##text", "a sentence", &e.value, ImGuiInputTextFlags_EnterReturnsTrue)) interpolate_at_alpha(s);
    }
    ImGui::SameLine(0, 3);
    if (ImGui::Button(e.is_file ? "text" : "file", ImVec2(40, 0))) {
        e.is_file = !e.is_file;
        e.value.clear();
        if (e.is_file) s.dialog.open_file(purpose, "Interpolation end: a motion file", s.settings.last_dir, kMotionFileTypes);
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip(e.is_file ? "use a sentence instead" : "use a motion file instead");
    ImGui::PopID();
}

}  // namespace

void interpolate_at_alpha(GuiState& s) {
    if (!interpolation_ready(s)) return;
    s.interp.requested_alpha = s.interp.alpha;
    request(s, {static_cast<double>(s.interp.alpha)});
}

void interpolate_strip(GuiState& s) {
    if (!interpolation_ready(s)) return;
    request(s, interpolation_alphas(s.interp.strip_steps));
}

void draw_interpolation_panel(GuiState& s) {
    InterpolationForm& f = s.interp;
    draw_endpoint(s, "A", f.a, "interp_a");
    draw_endpoint(s, "B", f.b, "interp_b");
    ImGui::Spacing();
    ImGui::SetNextItemWidth(-1);
    if (ImGui::SliderFloat("##alpha", &f.alpha, 0.0f, 1.0f, "alpha %.2f", ImGuiSliderFlags_AlwaysClamp)) interpolate_at_alpha(s);
    const bool spherical = radio_pair("Path", "linear", "spherical", f.spherical, nullptr);
    const bool shared_eps =
        radio_pair("Latent", "mean", "shared eps", f.shared_eps, "both ends sampled with ONE eps (seed and fact of the prompt panel)");
    if (spherical != f.spherical || shared_eps != f.shared_eps) {
        f.spherical = spherical;
        f.shared_eps = shared_eps;
        interpolate_at_alpha(s);
    }
    ImGui::SetNextItemWidth(110);
    ImGui::SliderInt("##k", &f.strip_steps, 2, 16, "%d steps");
    ImGui::SameLine();
    if (ImGui::Button("Decode strip", ImVec2(-1, 0))) interpolate_strip(s);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("K evenly spaced alphas decoded in one batch, laid out in a row");
    if (!f.status.empty()) ImGui::TextDisabled("%s", f.status.c_str());
}

}  // namespace tv
