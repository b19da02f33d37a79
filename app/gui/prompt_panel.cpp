// prompt_panel.cpp: the prompt panel (see panels.h): which model is loaded, the sentence with its
// unknown words marked, the request's settings, the history and examples.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/gui/panels.h"
#include "app/gui/widgets.h"
#include "model/glove.h"
#include "motion/format.h"

namespace tv {
namespace {

void draw_model_line(GuiState& s) {
    const ModelInfo& model = s.session.model();
    if (model.ready) {
        ImGui::TextColored(kOkColour, "Model");
        ImGui::SameLine();
        const std::string name = model.dir == s.default_dir ? "default" : std::filesystem::path(model.dir).filename().string();
        ImGui::TextUnformatted(name.c_str());
        ImGui::SameLine();
        ImGui::TextDisabled("%s", model.kind.c_str());
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("%s\n%s%s", model.dir.c_str(), model.summary.c_str(),
                              s.show_timings() ? format("\nloaded in %.2f s", model.load_seconds).c_str() : "");
    } else if (!model.load_error.empty()) {
        ImGui::TextColored(kErrorColour, "Model not loaded");
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", model.load_error.c_str());
    } else if (s.session.has_model_or_loading()) {
        ImGui::TextColored(kWarnColour, "Loading the model...");
    } else {
        ImGui::TextColored(kErrorColour, "No model loaded");
    }
    ImGui::SameLine(ImGui::GetWindowContentRegionMax().x - ImGui::CalcTextSize("Load...").x - 2 * ImGui::GetStyle().FramePadding.x);
    if (ImGui::SmallButton("Load...")) open_model_dialog(s);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("load another model bundle (a folder with config.json)");
}

// The prompt's words, unknown ones in red (the text encoder cannot see them), words outside the
// training sentences in amber (bundles of our trainer say which words training used). GloVe
// bundles split exactly like split_words; for DistilBERT the split only places the highlight, the
// tokenizer reports the unknown words.
void draw_word_line(GuiState& s) {
    const std::string& prompt = s.prompt.text;
    const std::vector<std::string> words = split_words(prompt);
    if (words.empty()) return;
    const ModelInfo& model = s.session.model();
    const bool tokens_current = s.session.tokens_for() == prompt;
    const std::set<std::string>& unknown_words = s.session.unknown_words();
    const auto is_unknown = [&](const std::string& w) { return tokens_current && unknown_words.count(w) > 0; };
    const auto is_outside = [&](const std::string& w) {
        return !is_unknown(w) && !model.training_words.empty() && model.training_words.count(w) == 0;
    };
    if (std::none_of(words.begin(), words.end(), [&](const std::string& w) { return is_unknown(w) || is_outside(w); })) {
        if (tokens_current && model.ready)
            ImGui::TextDisabled("%d word%s, all known to the text encoder", static_cast<int>(words.size()), words.size() == 1 ? "" : "s");
        return;
    }
    const float max_x = ImGui::GetWindowContentRegionMax().x;
    bool first = true;
    int unknown = 0, outside = 0;
    for (const std::string& w : words) {
        const bool u = is_unknown(w), o = is_outside(w);
        unknown += u;
        outside += o;
        const float width = ImGui::CalcTextSize(w.c_str()).x;
        if (!first) {
            ImGui::SameLine(0, 5);
            if (ImGui::GetCursorPosX() + width > max_x) ImGui::NewLine();
        }
        first = false;
        ImGui::TextColored(u ? kErrorColour : o ? kWarnColour : kDimColour, "%s", w.c_str());
        if (ImGui::IsItemHovered() && (u || o))
            ImGui::SetTooltip(u ? "unknown to the text encoder: it is ignored" : "never seen in training sentences");
    }
    if (unknown > 0)
        wrapped_text(kErrorColour, format("%d unknown word%s: the text encoder does not see %s.", unknown, unknown == 1 ? "" : "s",
                                          unknown == 1 ? "it" : "them"));
    if (outside > 0) wrapped_text(kWarnColour, "Outside the sentences the model was trained on: expect a loose match.");
}

void draw_request_settings(GuiState& s) {
    PromptRequest& r = s.prompt;
    const float label_w = 78;
    auto row_label = [&](const char* l) {
        ImGui::AlignTextToFramePadding();
        ImGui::TextUnformatted(l);
        ImGui::SameLine(label_w);
    };
    row_label("Duration");
    float dur = static_cast<float>(r.duration_seconds);
    ImGui::SetNextItemWidth(-92);
    if (ImGui::SliderFloat("##dur", &dur, 0.8f, 20.0f, "%.1f s"))  // whole 12.5-fps frames
        r.duration_seconds = std::clamp(std::round(dur * kTemosFps), 1.0f, static_cast<float>(kTemosMaxFrames)) / kTemosFps;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Ctrl+click to type a value (up to %d frames)", kTemosMaxFrames);
    ImGui::SameLine();
    const int frames = static_cast<int>(std::lround(r.duration_seconds * kTemosFps));
    ImGui::TextDisabled("%d frames", frames);
    if (frames < kTemosTrainedMinFrames || frames > kTemosTrainedMaxFrames)
        wrapped_text(kWarnColour, format("Trained on %d..%d frames: this length is outside.", kTemosTrainedMinFrames, kTemosTrainedMaxFrames));

    row_label("Samples");
    ImGui::BeginDisabled(r.mean);
    ImGui::SetNextItemWidth(-1);
    ImGui::SliderInt("##n", &r.samples, 1, 16, r.mean ? "1 (mean)" : "%d", ImGuiSliderFlags_AlwaysClamp);
    ImGui::EndDisabled();

    row_label("Seed");
    ImGui::SetNextItemWidth(-ImGui::CalcTextSize("Dice").x - 2 * ImGui::GetStyle().FramePadding.x - ImGui::GetStyle().ItemSpacing.x);
    ImGui::InputScalar("##seed", ImGuiDataType_S64, &r.seed, nullptr, nullptr, "%lld");
    ImGui::SameLine();
    if (ImGui::Button("Dice", ImVec2(-1, 0))) roll_seed(s);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("new random seed (G: new seed and generate)");

    row_label("Diversity");
    ImGui::BeginDisabled(r.mean);
    ImGui::SetNextItemWidth(-1);
    ImGui::SliderFloat("##fact", &r.fact, 0.0f, 3.0f, "fact %.2f");
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("fact: multiplier of sigma when sampling z = mu + fact * sigma * eps");
    ImGui::SetCursorPosX(label_w);
    ImGui::Checkbox("Mean latent (z = mu)", &r.mean);
}

void draw_generate_button(GuiState& s) {
    const WorkerStatus st = s.session.status();
    if (st.busy && st.lane == Lane::kGenerate) {
        ImGui::ProgressBar(st.progress >= 0 ? st.progress : 0.5f, ImVec2(-1, 28), (st.label + "...").c_str());
        return;
    }
    ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.20f, 0.42f, 0.72f, 1));
    ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ImVec4(0.26f, 0.50f, 0.82f, 1));
    if (ImGui::Button("Generate", ImVec2(-1, 28))) generate_from_prompt(s);
    ImGui::PopStyleColor(2);
}

void draw_history(GuiState& s) {
    PromptHistory& history = s.session.history();
    if (history.size() == 0) ImGui::TextDisabled("Prompts you generate appear here.");
    int remove = -1;
    ImGui::BeginChild("##history", ImVec2(0, std::min(120.0f, 22.0f * history.size() + 4)), false);
    for (int i = 0; i < history.size(); ++i) {
        const PromptRequest& r = history[i];
        ImGui::PushID(i);
        if (ImGui::Selectable(r.text.c_str(), false, 0, ImVec2(ImGui::GetContentRegionAvail().x - 24, 0))) s.prompt = r;
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("%s\n%.1f s, %d sample%s, seed %lld, fact %.2f%s\nclick to restore", r.text.c_str(),
                              r.duration_seconds, r.samples, r.samples == 1 ? "" : "s", r.seed, r.fact, r.mean ? ", mean" : "");
        ImGui::SameLine();
        if (ImGui::SmallButton("x")) remove = i;
        ImGui::PopID();
    }
    ImGui::EndChild();
    if (remove >= 0) history.remove(remove);
}

// A spread of the model's reference sentences (the training phrasings of our own bundles).
std::vector<std::string> example_prompts(const GuiState& s) {
    const std::vector<ReferencePoint>& refs = s.session.model().references;
    std::vector<std::string> out;
    for (size_t i = 0; i < refs.size() && out.size() < 8; i += std::max<size_t>(1, refs.size() / 8)) out.push_back(refs[i].text);
    return out;
}

}  // namespace

void roll_seed(GuiState& s) {
    static std::mt19937_64 rng(std::random_device{}());
    s.prompt.seed = static_cast<long long>(rng() % 100000);
}

void generate_from_prompt(GuiState& s) {
    if (normalise_prompt(s.prompt.text).empty()) {
        s.set_error("type a sentence first (e.g. \"a person walks forward\")");
        return;
    }
    s.last_generated_text = s.prompt.text;
    s.generate_submitted_at = now_seconds();
    s.session.generate(s.prompt);
}

void draw_prompt_panel(GuiState& s) {
    draw_model_line(s);
    ImGui::Spacing();
    ImGui::SetNextItemWidth(-1);
    if (ImGui::InputTextWithHint("##prompt", "Describe a motion, then press Enter", &s.prompt.text, ImGuiInputTextFlags_EnterReturnsTrue)) {
        generate_from_prompt(s);
        ImGui::SetKeyboardFocusHere(-1);  // keep typing the next variant
    }
    s.session.tokenize(s.prompt.text);
    draw_word_line(s);
    ImGui::Spacing();
    draw_request_settings(s);
    ImGui::Spacing();
    draw_generate_button(s);
    ImGui::Spacing();
    if (ImGui::CollapsingHeader("History", ImGuiTreeNodeFlags_DefaultOpen)) draw_history(s);
    if (ImGui::CollapsingHeader("Examples")) {
        for (const std::string& e : example_prompts(s))
            if (ImGui::Selectable(e.c_str())) {
                s.prompt.text = e;
                generate_from_prompt(s);
            }
    }
}

}  // namespace tv
