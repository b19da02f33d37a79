// session.cpp: see session.h.
#include "app/session/session.h"

#include <filesystem>
#include <optional>
#include <stdexcept>

#include "motion/error.h"
#include "motion/export_file.h"
#include "motion/format.h"
#include "motion/import.h"

namespace fs = std::filesystem;

namespace tv {
namespace {

// The latent map's sentences when the bundle names none (the converted official model): typical
// KIT-ML phrasings.
const std::vector<std::string>& kit_reference_sentences() {
    static const std::vector<std::string> k = {
        "a person walks forward",
        "a person walks backwards",
        "a person runs forward",
        "a person jumps up and down",
        "a person waves with the right hand",
        "a person waves with both hands",
        "a person kicks with the left leg",
        "a person squats down",
        "a person turns around",
        "a person walks in a circle",
        "a person throws a ball",
        "a person bows",
        "a person dances",
        "a person sits down",
        "a person stands up",
        "a person walks forward slowly",
        "a person jogs in place",
        "a person raises both arms",
    };
    return k;
}

SessionEvent event_of(SessionEvent::Kind kind, std::string message) {
    SessionEvent e;
    e.kind = kind;
    e.message = std::move(message);
    return e;
}

std::set<std::string> normalised_words(const std::vector<std::string>& words) {
    std::set<std::string> out;
    for (const std::string& w : words) out.insert(normalise_prompt(w));
    return out;
}

}  // namespace

// What a finished request hands back to the UI thread; which fields are set depends on `kind`.
struct Session::Result {
    SessionEvent::Kind kind = SessionEvent::Kind::kFailed;
    double seconds = 0;                  // how long the job ran (the worker's Completion::seconds)
    std::uint64_t model_generation = 0;  // model_generation_ when the request was made
    std::uint64_t interp_request = 0;    // kInterpolated: interp_request_ when it was made
    ModelInfo model;                     // kModelLoaded
    PromptRequest prompt;                // kGenerated
    Generation generation;               // kGenerated
    InterpolateRequest interpolation;    // kInterpolated
    LatentGaussian end_a, end_b;         // kInterpolated: the encoded ends
    Interpolation decoded;               // kInterpolated
    Motion motion;                       // kDecoded, kImported
    Latent latent;                       // kDecoded, kImported
    std::string text;                    // kTokens: the text; kImported: the path; kExported: the path
    std::string note;                    // kImported: why the motion was not encoded
    std::set<std::string> unknown_words;  // kTokens, kGenerated
    int exported = 0;                    // kExported
};

Session::Session(int threads) : threads_(threads) {}

Session::~Session() = default;

void Session::submit(Lane lane, const std::string& label, std::function<Result(const JobContext&)> job) {
    const std::uint64_t generation = model_generation_;
    worker_.submit(lane, label, [this, job, generation](const JobContext& ctx) -> ApplyFn {
        auto result = std::make_shared<Result>(job(ctx));
        result->model_generation = generation;
        // Runs on the UI thread, inside poll(): hands the typed result over to apply().
        return [this, result] { finished_.push_back(result); };
    });
}

bool Session::has_model_or_loading() const { return model_.ready || worker_.latest(Lane::kModel) != 0; }

void Session::load_model(const std::string& dir) {
    model_.load_error.clear();
    ++model_generation_;
    auto holder = worker_model_;
    const int threads = threads_;
    submit(Lane::kModel, "loading model", [holder, dir, threads](const JobContext& ctx) {
        ctx.set_progress(-1, "reading " + dir);
        TemosParams tp = temos_default_params();
        tp.threads = threads;
        std::unique_ptr<Temos> model = Temos::load(dir, tp);
        Result r;
        r.kind = SessionEvent::Kind::kModelLoaded;
        const BundleConfig& cfg = model->config();
        ModelInfo& info = r.model;
        info.ready = true;
        info.dir = dir;
        info.kind = text_encoder_kind_name(cfg.text_encoder.kind);
        info.summary = model->summary();
        info.load_seconds = model->load_seconds();
        info.references_from_bundle = !cfg.texts.reference_sentences.empty();
        info.training_words = normalised_words(cfg.texts.training_words);
        ctx.set_progress(-1, "encoding reference sentences");
        const std::vector<std::string>& texts =
            info.references_from_bundle ? cfg.texts.reference_sentences : kit_reference_sentences();
        for (const EncodedText& e : model->encode_texts(texts)) info.references.push_back({e.text, e.latent.mu});
        // A newer load is queued: this model is never shown, so the worker must not use it either.
        if (!ctx.superseded()) *holder = std::move(model);
        return r;
    });
}

void Session::refuse(Lane lane, const std::string& message) {
    SessionEvent e = event_of(SessionEvent::Kind::kFailed, message);
    e.lane = lane;
    pending_events_.push_back(e);
}

void Session::generate(const PromptRequest& request) {
    if (!has_model_or_loading()) return refuse(Lane::kGenerate, "no model loaded: File > Load model...");
    GenerateOptions o;
    o.samples = request.samples;
    o.seed = request.seed;
    o.fact = request.fact;
    o.mean = request.mean;
    try {
        o.frames = duration_frames(request.duration_seconds, false, "duration");
    } catch (const InputError& e) {
        return refuse(Lane::kGenerate, e.what());
    }
    history_.push(request);
    auto holder = worker_model_;
    const int n = request.mean ? 1 : request.samples;
    submit(Lane::kGenerate, format("generating %d sample%s", n, n == 1 ? "" : "s"), [holder, request, o](const JobContext& ctx) {
        if (!*holder) throw std::runtime_error("the model failed to load; load another with File > Load model...");
        ctx.set_progress(0.2f, "encoding and decoding");
        Result r;
        r.kind = SessionEvent::Kind::kGenerated;
        r.prompt = request;
        r.generation = (*holder)->generate(request.text, o, [&ctx] { return ctx.superseded(); });
        r.unknown_words = normalised_words(r.generation.text.tokens.unknown_words);
        return r;
    });
}

void Session::tokenize(const std::string& text) {
    if (!model_.ready || text == tokens_for_) return;
    tokens_for_ = text;
    auto holder = worker_model_;
    submit(Lane::kTokens, "tokenizing", [holder, text](const JobContext&) {
        Result r;
        r.kind = SessionEvent::Kind::kTokens;
        r.text = text;
        if (*holder && !normalise_prompt(text).empty()) r.unknown_words = normalised_words((*holder)->tokenize(text).unknown_words);
        return r;
    });
}

void Session::interpolate(const InterpolateRequest& request) {
    const std::uint64_t id = ++interp_request_;
    const bool memo_valid = loaded_generation_ == model_generation_;
    if (memo_valid && request.alphas.size() == 1) {
        const LatentGaussian* ea = interp_cache_.find_encoding(request.a);
        const LatentGaussian* eb = interp_cache_.find_encoding(request.b);
        const Motion* m = interp_cache_.find_decoded(request.a, request.b, request.options, request.alphas[0]);
        if (m && ea && eb) {
            // The latent only places the sample on the map, which draws the path of the means.
            const Latent z = interpolate_latent(ea->mu, eb->mu, request.alphas[0], request.options.spherical);
            samples_.replace(SampleOrigin::kInterpolation, {*m}, {z});
            fit_timeline();
            SessionEvent e = event_of(SessionEvent::Kind::kInterpolated, format("alpha %.3f (cached)", request.alphas[0]));
            e.motions = 1;
            e.cached = true;
            pending_events_.push_back(e);
            return;
        }
    }
    // Ends already encoded are not encoded again: copies of their encodings go with the job.
    std::optional<LatentGaussian> cached_a, cached_b;
    if (memo_valid) {
        if (const LatentGaussian* ea = interp_cache_.find_encoding(request.a)) cached_a = *ea;
        if (const LatentGaussian* eb = interp_cache_.find_encoding(request.b)) cached_b = *eb;
    }
    auto holder = worker_model_;
    const std::string label = request.alphas.size() == 1 ? format("interpolating at %.2f", request.alphas[0])
                                                         : format("decoding a strip of %d", static_cast<int>(request.alphas.size()));
    submit(Lane::kInterpolation, label, [holder, request, cached_a, cached_b, id](const JobContext& ctx) {
        if (!*holder) throw std::runtime_error("no model loaded");
        Temos& model = **holder;
        Result r;
        r.kind = SessionEvent::Kind::kInterpolated;
        r.interp_request = id;
        r.interpolation = request;
        r.end_a = cached_a ? *cached_a : model.encode_endpoint(request.a);
        r.end_b = cached_b ? *cached_b : model.encode_endpoint(request.b);
        ctx.set_progress(0.3f, "decoding");
        r.decoded = model.interpolate_encoded(r.end_a, r.end_b, request.a.name(), request.b.name(), request.alphas,
                                              request.options);
        return r;
    });
}

void Session::decode_latent(const Latent& z, const std::string& label, int frames) {
    auto holder = worker_model_;
    submit(Lane::kLatent, "decoding a latent", [holder, z, label, frames](const JobContext&) {
        if (!*holder) throw std::runtime_error("no model loaded");
        Result r;
        r.kind = SessionEvent::Kind::kDecoded;
        r.motion = (*holder)->decode({z}, frames).front();
        r.motion.label = label;
        r.motion.provenance.source = "latent";
        r.motion.provenance.text = label;
        r.latent = z;
        return r;
    });
}

void Session::import_motion(const std::string& path) {
    auto holder = worker_model_;
    submit(Lane::kImport, "importing " + fs::path(path).filename().string(), [holder, path](const JobContext&) {
        Result r;
        r.kind = SessionEvent::Kind::kImported;
        r.text = path;
        r.motion = load_motion_file(path);
        if (*holder) {
            try {
                r.latent = (*holder)->encode_motion(r.motion).mu;  // places the file on the latent map
            } catch (const std::exception& e) {
                r.note = std::string(" (not encoded: ") + e.what() + ")";
            }
        }
        return r;
    });
}

void Session::export_motions(const std::string& path, std::vector<Motion> motions) {
    if (motions.empty()) return refuse(Lane::kExport, "nothing to export: tick the samples to export in the Samples list");
    auto shared = std::make_shared<const std::vector<Motion>>(std::move(motions));
    submit(Lane::kExport, "exporting " + fs::path(path).filename().string(), [shared, path](const JobContext&) {
        export_motions_to_file(path, *shared, ExportFileOptions{});
        Result r;
        r.kind = SessionEvent::Kind::kExported;
        r.text = path;
        r.exported = static_cast<int>(shared->size());
        return r;
    });
}

void Session::fit_timeline() { timeline_.set_length(samples_.max_visible_frames(), kTemosFps); }

void Session::apply(Result& r, std::vector<SessionEvent>& events) {
    SessionEvent e;
    e.kind = r.kind;
    e.seconds = r.seconds;
    switch (r.kind) {
    case SessionEvent::Kind::kModelLoaded:
        model_ = std::move(r.model);
        loaded_generation_ = r.model_generation;
        interp_cache_.clear();
        // Latents of another model live in another space: off the map.
        for (int i = 0; i < samples_.size(); ++i) samples_[i].latent.clear();
        samples_.touch();
        tokens_for_.clear();
        e.message = "model loaded: " + model_.kind;
        break;
    case SessionEvent::Kind::kGenerated: {
        const PromptRequest& req = r.prompt;
        std::vector<long long> seeds(r.generation.motions.size(), req.mean ? -1 : req.seed);
        e.motions = static_cast<int>(r.generation.motions.size());
        samples_.replace(SampleOrigin::kGenerated, std::move(r.generation.motions), std::move(r.generation.latents), seeds);
        unknown_words_ = r.unknown_words;
        tokens_for_ = req.text;
        break;
    }
    case SessionEvent::Kind::kTokens:
        if (r.text == tokens_for_) unknown_words_ = r.unknown_words;
        break;
    case SessionEvent::Kind::kInterpolated: {
        if (r.interp_request != interp_request_) return;  // a newer request was answered already
        const InterpolateRequest& q = r.interpolation;
        if (r.model_generation == model_generation_ && loaded_generation_ == model_generation_) {
            interp_cache_.store_encoding(q.a, r.end_a);
            interp_cache_.store_encoding(q.b, r.end_b);
            for (size_t i = 0; i < r.decoded.motions.size(); ++i)
                interp_cache_.store_decoded(q.a, q.b, q.options, r.decoded.alphas[i], r.decoded.motions[i]);
        }
        e.motions = static_cast<int>(r.decoded.motions.size());
        samples_.replace(SampleOrigin::kInterpolation, std::move(r.decoded.motions), std::move(r.decoded.latents));
        if (e.motions > 1) {
            // A strip is read as a row of its own: the other samples step aside (their checkboxes
            // bring them back).
            for (int i = 0; i < samples_.size(); ++i)
                if (samples_[i].origin != SampleOrigin::kInterpolation) samples_[i].visible = false;
            samples_.touch();
            e.message = format("strip of %d decoded in one batch", e.motions);
        } else {
            e.message = format("alpha %.3f decoded", q.alphas[0]);
        }
        break;
    }
    case SessionEvent::Kind::kDecoded:
        samples_.replace(SampleOrigin::kLatentPoint, {r.motion}, {r.latent});
        e.motions = 1;
        break;
    case SessionEvent::Kind::kImported:
        samples_.add(SampleOrigin::kImported, r.motion, r.latent);
        e.motions = 1;
        e.message = "imported " + r.text + format(" (%d frames)", r.motion.frames()) + r.note;
        break;
    case SessionEvent::Kind::kExported:
        e.message = format("exported %d motion%s to ", r.exported, r.exported == 1 ? "" : "s") + r.text;
        break;
    case SessionEvent::Kind::kFailed:
        break;
    }
    fit_timeline();
    events.push_back(std::move(e));
}

std::vector<SessionEvent> Session::poll() {
    std::vector<SessionEvent> events = std::move(pending_events_);
    pending_events_.clear();
    for (Completion& c : worker_.take_completed()) {
        if (!c.error.empty()) {
            if (c.lane == Lane::kModel) {
                // The worker keeps the model it had (if any), and so does the UI: ready stays as
                // it was, the error is shown until the next load.
                model_.load_error = c.error;
                loaded_generation_ = model_generation_;
            }
            SessionEvent e = event_of(SessionEvent::Kind::kFailed, c.label + ": " + c.error);
            e.lane = c.lane;
            events.push_back(e);
            continue;
        }
        try {
            c.apply();
            for (auto& r : finished_) {
                r->seconds = c.seconds;  // the worker's own measure of the job
                apply(*r, events);
            }
        } catch (const std::exception& e) {
            SessionEvent failed = event_of(SessionEvent::Kind::kFailed, c.label + ": " + e.what());
            failed.lane = c.lane;
            events.push_back(failed);
        }
        finished_.clear();
    }
    return events;
}

bool Session::idle() const { return worker_.idle(); }

bool Session::wait_idle(double timeout_seconds) const { return worker_.wait_idle(timeout_seconds); }

}  // namespace tv
