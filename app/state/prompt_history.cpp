// prompt_history.cpp: see prompt_history.h.
#include "app/state/prompt_history.h"

#include <algorithm>
#include <cctype>

#include <nlohmann/json.hpp>

namespace tv {

std::string normalise_prompt(const std::string& text) {
    std::string out;
    bool space = false;
    for (unsigned char c : text) {
        if (std::isspace(c)) {
            space = !out.empty();
            continue;
        }
        if (space) out.push_back(' ');
        space = false;
        out.push_back(static_cast<char>(std::tolower(c)));
    }
    return out;
}

void PromptHistory::push(const PromptRequest& request) {
    const std::string key = normalise_prompt(request.text);
    if (key.empty()) return;
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                  [&](const PromptRequest& e) { return normalise_prompt(e.text) == key; }),
                   entries_.end());
    entries_.insert(entries_.begin(), request);
    if (static_cast<int>(entries_.size()) > capacity_) entries_.resize(static_cast<size_t>(capacity_));
}

void PromptHistory::remove(int index) {
    if (index >= 0 && index < size()) entries_.erase(entries_.begin() + index);
}

nlohmann::json PromptHistory::to_json() const {
    nlohmann::json arr = nlohmann::json::array();
    for (const PromptRequest& e : entries_)
        arr.push_back({{"text", e.text},
                       {"duration", e.duration_seconds},
                       {"samples", e.samples},
                       {"seed", e.seed},
                       {"fact", e.fact},
                       {"mean", e.mean}});
    return arr;
}

void PromptHistory::from_json(const nlohmann::json& j) {
    entries_.clear();
    if (!j.is_array()) return;
    for (const nlohmann::json& e : j) {
        if (!e.is_object() || !e.contains("text") || !e["text"].is_string()) continue;
        PromptRequest r;
        r.text = e["text"].get<std::string>();
        if (e.contains("duration") && e["duration"].is_number()) r.duration_seconds = e["duration"].get<double>();
        if (e.contains("samples") && e["samples"].is_number_integer()) r.samples = std::clamp(e["samples"].get<int>(), 1, 16);
        if (e.contains("seed") && e["seed"].is_number_integer()) r.seed = e["seed"].get<long long>();
        if (e.contains("fact") && e["fact"].is_number()) r.fact = e["fact"].get<float>();
        if (e.contains("mean") && e["mean"].is_boolean()) r.mean = e["mean"].get<bool>();
        if (normalise_prompt(r.text).empty() || static_cast<int>(entries_.size()) >= capacity_) continue;
        entries_.push_back(r);
    }
}

}  // namespace tv
