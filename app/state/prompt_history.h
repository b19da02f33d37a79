// prompt_history.h: the prompts the user generated, most recent first, with the settings that
// produced them, so a click restores the whole request (text, duration, samples, seed, fact, mean).
// Persisted in the settings file; plain C++ so the tests can check ordering and de-duplication.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace tv {

struct PromptRequest {
    std::string text;
    double duration_seconds = 5.0;  // the model layer's default (kTemosDefaultSeconds)
    int samples = 3;
    long long seed = 0;
    float fact = 1.0f;
    bool mean = false;

    bool operator==(const PromptRequest& o) const {
        return text == o.text && duration_seconds == o.duration_seconds && samples == o.samples && seed == o.seed &&
               fact == o.fact && mean == o.mean;
    }
};

class PromptHistory {
public:
    static constexpr int kDefaultCapacity = 40;

    PromptHistory() : PromptHistory(kDefaultCapacity) {}
    explicit PromptHistory(int capacity) : capacity_(capacity) {}

    // Puts `request` first. An entry with the same text (ignoring case and surrounding spaces) is
    // replaced rather than repeated: the history lists sentences, each with its latest settings.
    // Empty texts are ignored.
    void push(const PromptRequest& request);
    void remove(int index);
    void clear() { entries_.clear(); }

    int size() const { return static_cast<int>(entries_.size()); }
    const PromptRequest& operator[](int i) const { return entries_[static_cast<size_t>(i)]; }
    const std::vector<PromptRequest>& entries() const { return entries_; }

    nlohmann::json to_json() const;
    // Reads what to_json wrote; malformed entries are skipped (a hand-edited file never blocks start).
    void from_json(const nlohmann::json& j);

private:
    int capacity_;
    std::vector<PromptRequest> entries_;
};

// Normalised form used for de-duplication: lower case, single spaces, trimmed.
std::string normalise_prompt(const std::string& text);

}  // namespace tv
