// session.h: what the window works on, without the window: the loaded model, the worker thread
// that runs it, the samples on screen, the timeline, the interpolation memo and the prompt history.
//
// Every front end that shows motions goes through this (the window today; a second front end
// would too), and every model call of the session goes through the model layer's one generation
// and interpolation API (model/temos.h: Temos::generate, Temos::interpolate_encoded), the API the
// CLI calls, so a sample made here carries the same joints, label and provenance as the same
// request on the command line (tests/app/session_test.cpp).
//
// Requests go in as typed values and run on the worker (app/state/request_worker.h); their results
// come back as typed values and are applied to the state in one place, poll(), on the calling
// (UI) thread. poll() returns what happened, so the window can react (a message, a layout change)
// without the session knowing about panels. Plain C++: no ImGui, no GL.
//
// Basic usage:
//   tv::Session s;
//   s.load_model("assets/default-model");
//   tv::PromptRequest r;  r.text = "a person walks forward";
//   s.generate(r);
//   s.wait_idle(60);
//   for (const tv::SessionEvent& e : s.poll()) ...;   // the samples are in s.samples()
#pragma once

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "app/state/interpolation_cache.h"
#include "app/state/latent_map.h"
#include "app/state/prompt_history.h"
#include "app/state/request_worker.h"
#include "app/state/sample_set.h"
#include "app/state/timeline.h"
#include "model/temos.h"

namespace tv {

// A sentence placed on the latent map.
struct ReferencePoint {
    std::string text;
    Latent mu;
};

// What the UI shows of the loaded model (the model object itself lives on the worker).
struct ModelInfo {
    bool ready = false;
    std::string dir, kind, summary;
    std::string load_error;  // why the last load failed ("" while none failed)
    double load_seconds = 0;
    // The latent map's grey points: the bundle's own reference sentences, else typical KIT-ML ones.
    std::vector<ReferencePoint> references;
    bool references_from_bundle = false;
    // Words of the sentences the bundle was trained on (empty when the bundle does not say).
    std::set<std::string> training_words;
};

// Motions between two ends at the given alphas: one alpha for the slider, K for a strip.
struct InterpolateRequest {
    LatentEndpoint a, b;
    std::vector<double> alphas;
    InterpolationOptions options;  // steps is unused (the alphas say it)
};

struct SessionEvent {
    enum class Kind { kModelLoaded, kGenerated, kInterpolated, kDecoded, kImported, kExported, kTokens, kFailed };
    Kind kind = Kind::kFailed;
    std::string message;   // for the status line: what happened, or the error
    int motions = 0;       // how many motions arrived
    double seconds = 0;    // how long the worker took
    bool cached = false;   // kInterpolated: served from the memo without the model
    Lane lane = Lane::kModel;  // kFailed: which request failed
};

class Session {
public:
    // threads: torch threads for the model (the window keeps one core for itself: 1).
    explicit Session(int threads = 1);
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;

    // --- requests (each returns at once; the result arrives through poll()) ---
    void load_model(const std::string& dir);
    // The prompt panel's request (duration in seconds, rounded to 12.5-fps frames as the CLI
    // does); it goes into the history. Refused (a kFailed event from the next poll) when no model
    // is loaded or loading, or the duration is out of range.
    void generate(const PromptRequest& request);
    // The words of `text` the text encoder does not know (event kTokens); repeated texts are not
    // tokenised twice.
    void tokenize(const std::string& text);
    // A single alpha already decoded for the same ends and options is served from the memo.
    void interpolate(const InterpolateRequest& request);
    void decode_latent(const Latent& z, const std::string& label, int frames);
    void import_motion(const std::string& path);
    // Writes the motions (as shown: the caller applies foot clean-up) to one file by extension.
    void export_motions(const std::string& path, std::vector<Motion> motions);

    // Applies the finished requests to the state, oldest first, and says what happened.
    std::vector<SessionEvent> poll();
    bool idle() const;
    bool wait_idle(double timeout_seconds) const;
    bool has_model_or_loading() const;
    WorkerStatus status() const { return worker_.status(); }

    // --- state (UI thread) ---
    const ModelInfo& model() const { return model_; }
    SampleSet& samples() { return samples_; }
    const SampleSet& samples() const { return samples_; }
    Timeline& timeline() { return timeline_; }
    const Timeline& timeline() const { return timeline_; }
    const InterpolationCache& interpolation_cache() const { return interp_cache_; }
    PromptHistory& history() { return history_; }
    // Unknown words of the last tokenised text, and which text that was.
    const std::set<std::string>& unknown_words() const { return unknown_words_; }
    const std::string& tokens_for() const { return tokens_for_; }
    // Keeps the timeline as long as the longest visible sample (after the caller edits visibility).
    void fit_timeline();

private:
    struct Result;
    void submit(Lane lane, const std::string& label, std::function<Result(const JobContext&)> job);
    // A request refused before it reached the worker: a kFailed event from the next poll().
    void refuse(Lane lane, const std::string& message);
    void apply(Result& result, std::vector<SessionEvent>& events);

    int threads_;
    std::shared_ptr<std::unique_ptr<Temos>> worker_model_ = std::make_shared<std::unique_ptr<Temos>>();
    // Which model a result belongs to: bumped by every load_model; loaded_generation_ is the one
    // the worker holds as far as the UI thread knows. While they differ a load is pending, and the
    // interpolation memo (of the old model's latents) is neither read nor filled.
    std::uint64_t model_generation_ = 0, loaded_generation_ = 0;
    // The newest interpolation request: an older one's result (still decoding when the slider moved
    // to an alpha served from the memo) is dropped.
    std::uint64_t interp_request_ = 0;
    ModelInfo model_;
    SampleSet samples_;
    Timeline timeline_;
    InterpolationCache interp_cache_;
    PromptHistory history_;
    std::set<std::string> unknown_words_;
    std::string tokens_for_;
    std::vector<std::shared_ptr<Result>> finished_;  // results the worker handed back
    std::vector<SessionEvent> pending_events_;       // events of requests refused at once
    // Last: destroyed first, so its thread is gone before the state above.
    RequestWorker worker_;
};

}  // namespace tv
