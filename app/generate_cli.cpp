// generate_cli.cpp: --text / --interpolate: motions from the model for the headless front end.
//
// Loads the bundle once (--model DIR, or the default model shipped under assets/), then:
//   --text "..." (repeatable)  N samples per text (--samples, --seed, --fact, --mean), all of one
//                              duration (--duration, default kTemosDefaultSeconds = 5 s = 63
//                              frames), so the exporter can stack them as [N, T, 21, 3];
//   --interpolate A B          K = --steps motions from A to B (each a text or a motion file),
//                              linear (or --spherical) on shared-eps samples (or --interpolate-mean).
// Motions are in the TEMOS frame at 12.5 fps, with label and provenance set for the exporters.
#include <cstdio>
#include <filesystem>

#include "app/model_commands.h"
#include "model/default_model.h"
#include "model/temos.h"
#include "motion/error.h"
#include "motion/format.h"

namespace tv {
namespace {

// A text or a motion file: a path that exists and has a motion extension is a file.
LatentEndpoint endpoint_from_arg(const std::string& arg) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path p(arg);
    std::string ext = p.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if ((ext == ".bvh" || ext == ".npy" || ext == ".csv") && fs::is_regular_file(p, ec)) return LatentEndpoint::from_file(arg);
    if (ext == ".bvh" || ext == ".npy")
        throw InputError("--interpolate: '" + arg + "' looks like a motion file but does not exist");
    return LatentEndpoint::from_text(arg);
}

void note_tokens(const Temos& model, const std::string& text) {
    const TextTokens tokens = model.tokenize(text);
    if (tokens.unknown_words.empty()) return;
    std::string list;
    for (const auto& w : tokens.unknown_words) list += (list.empty() ? "" : ", ") + w;
    std::fprintf(stderr, "note: the model does not know these words of \"%s\": %s\n", printable(text).c_str(),
                 printable(list).c_str());
}

}  // namespace

std::vector<Motion> generate_motions(const CliParams& params) {
    const std::string dir = params.model_dir.empty() ? default_model_dir_or_throw() : params.model_dir;
    if (params.samples < 1 || params.samples > kTemosMaxSamples)
        throw InputError("--samples: must be 1.." + std::to_string(kTemosMaxSamples) + ", got " +
                         std::to_string(params.samples));
    const int frames = params.duration.value < 0 ? duration_frames(kTemosDefaultSeconds, false, "--duration")
                                                 : duration_frames(params.duration.value, params.duration.in_frames,
                                                                   "--duration");
    if (static_cast<long long>(params.samples) * frames > kTemosMaxSampleFrames)
        throw InputError("--samples " + std::to_string(params.samples) + " x --duration " + std::to_string(frames) +
                         "f: " + std::to_string(static_cast<long long>(params.samples) * frames) +
                         " frames to decode at once, more than the " + std::to_string(kTemosMaxSampleFrames) +
                         " one request may (about 1 GB); ask for fewer samples or a shorter duration");
    if (frames < kTemosTrainedMinFrames || frames > kTemosTrainedMaxFrames)
        std::fprintf(stderr, "note: %d frames (%.1f s) is outside the 10..500 frames the official model was trained on\n",
                     frames, frames / kTemosFps);
    if (params.mean && params.samples > 1)
        std::fprintf(stderr, "note: --mean gives one motion per text (z = mu is the same for every sample)\n");

    TemosParams tp = temos_default_params();
    tp.threads = 0;  // the CLI has the machine to itself: torch's default (all cores)
    tp.bf16_text_encoder = params.bf16;
    auto model = Temos::load(dir, tp);
    if (params.verbose) std::fprintf(stderr, "model: %s (loaded in %.2f s)\n", model->summary().c_str(), model->load_seconds());

    std::vector<Motion> out;
    for (size_t t = 0; t < params.texts.size(); ++t) {
        const std::string& text = params.texts[t];
        note_tokens(*model, text);
        GenerateOptions o;
        o.samples = params.samples;
        o.seed = params.seed;
        o.fact = params.fact;
        o.mean = params.mean;
        o.frames = frames;
        std::vector<Motion> motions = model->generate(text, o).motions;
        for (Motion& m : motions) {
            if (params.texts.size() > 1) m.label = "t" + std::to_string(t + 1) + " " + m.label;
            out.push_back(std::move(m));
        }
    }
    if (!params.interpolate.empty()) {
        if (params.interpolate.size() != 2) throw InputError("--interpolate: needs exactly two arguments A B");
        LatentEndpoint a = endpoint_from_arg(params.interpolate[0]);
        LatentEndpoint b = endpoint_from_arg(params.interpolate[1]);
        if (!a.is_motion()) note_tokens(*model, a.text);
        if (!b.is_motion()) note_tokens(*model, b.text);
        InterpolationOptions o;
        o.steps = params.steps;
        o.spherical = params.spherical;
        o.use_mean = params.interpolate_mean || params.mean;
        o.seed = params.seed;
        o.fact = params.fact;
        o.frames = frames;
        std::vector<Motion> motions = model->interpolate(a, b, o).motions;
        for (Motion& m : motions) out.push_back(std::move(m));
    }
    return out;
}

}  // namespace tv
