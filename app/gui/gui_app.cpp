// gui_app.cpp: the temos-viz window (see gui_app.h).
//
// What it optimises for: a sentence typed and a motion on screen with no perceptible wait, and
// a UI that never freezes or crashes whatever the model does. Model calls go to the worker thread;
// results come back as closures applied on the UI thread; every failure ends up as a message.
//
// Index
//   [SECTION] Helpers
//   [SECTION] Impl: the state of the window
//   [SECTION] Lifecycle: window, ImGui, settings
//   [SECTION] Model requests (worker jobs)
//   [SECTION] Scene: samples -> renderer input
//   [SECTION] Panels: menu, prompt, samples, viewport, timeline, interpolation, latent map, status
//   [SECTION] Keyboard shortcuts
//   [SECTION] Script runner (--gui-script) and benchmark figures
//   [SECTION] Main loop
#include "app/gui/gui_app.h"

#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <imgui_stdlib.h>

#include "app/gui/file_dialog.h"
#include "app/gui/glfw_context.h"
#include "app/gui/viewport_target.h"
#include "app/state/gui_script.h"
#include "app/state/interpolation_cache.h"
#include "app/state/latent_math.h"
#include "motion/export_file.h"
#include "model/latent_interpolation.h"
#include "app/state/request_worker.h"
#include "app/state/sample_set.h"
#include "app/state/settings.h"
#include "app/state/timeline.h"
#include "model/default_model.h"
#include "train/sentences.h"
#include "model/temos.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/foot_cleanup.h"
#include "motion/format.h"
#include "motion/import.h"
#include "renderer/scene_renderer.h"

namespace fs = std::filesystem;

namespace tv {

// ============================================================================================
// [SECTION] Helpers
// ============================================================================================
namespace {

// Ctrl+C in the terminal (or a SIGTERM) closes the window the normal way, so settings are saved.
volatile std::sig_atomic_t g_stop_requested = 0;
void on_stop_signal(int) { g_stop_requested = 1; }

double now_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool key_pressed(ImGuiKey key, bool repeat = true) { return ImGui::IsKeyPressed(ImGui::GetKeyIndex(key), repeat); }

ImVec4 to_imvec(const glm::vec3& c, float a = 1.0f) { return ImVec4(c.r, c.g, c.b, a); }

// Lower-case words of a prompt for the highlight line. GloVe bundles split exactly like this; for
// DistilBERT the split only places the highlight, the tokenizer reports the unknown words.
std::vector<std::string> prompt_words(const std::string& text) { return split_words(text); }

// Sentences for the latent map and the example list when the bundle is not ours (DistilBERT kind,
// e.g. the converted official model): typical KIT-ML phrasings.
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

struct ReferencePoint {
    std::string text;
    Latent mu;
};

struct BenchFigures {
    std::vector<double> idle_ms, busy_ms;
    std::vector<double> viewport_ms;  // the 3D pass alone (bench mode finishes the GPU around it)
    std::vector<double> reuse_ms;     // whole frames that reused the viewport picture (UI only)
    std::vector<double> enter_to_frame_ms;
    double sweep_seconds = 0;
    int sweep_updates = 0;
};

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const size_t i = static_cast<size_t>(std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1) + 0.5);
    return v[i];
}

double mean_of(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0 : s / static_cast<double>(v.size());
}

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
    // Neutral greys with one blue accent: the viewport's light stage stays the brightest thing.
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

}  // namespace

// ============================================================================================
// [SECTION] Impl: the state of the window
// ============================================================================================
struct GuiApp::Impl {
    GuiStart params;
    bool scripted = false;
    bool bench = false;

    // Window and drawing.
    std::unique_ptr<GlfwContext> window;
    std::unique_ptr<SceneRenderer> renderer;
    ViewportTarget viewport_target;
    Camera camera;        // what the user asked for (mode, angles, ...)
    Camera shown_camera;  // what the renderer resolved last frame (start of a mouse drag)
    std::string gl_renderer;
    std::string default_dir;  // the shipped model's folder, "" when there is none
    std::string ini_path;

    // App state (app/state/).
    GuiSettings settings;
    std::string settings_folder;
    SampleSet samples;
    int samples_version = 0;  // bumped on every change of the list or a sample's motion
    Timeline timeline;
    InterpolationCache interp_cache;
    RequestWorker worker;
    FileDialog dialog;

    // Prompt panel.
    std::string prompt;
    double duration_seconds = kTemosDefaultSeconds;
    int num_samples = 3;
    long long seed = 0;
    float fact = 1.0f;
    bool mean_latent = false;
    std::string tokens_for;                   // prompt the token info belongs to
    std::set<std::string> unknown_words;      // from the tokenizer
    std::set<std::string> training_vocabulary;  // GloVe bundles: words of the training phrasings
    std::string last_generated_text;

    // Interpolation panel.
    InterpEndpoint interp_a, interp_b;
    float interp_alpha = 0.5f;
    InterpMethod interp_method = InterpMethod::kLinear;
    InterpLatent interp_latent = InterpLatent::kMean;
    int strip_steps = 5;
    float requested_alpha = -1.0f;  // alpha of the decode in flight (-1: none)
    std::string interp_status;

    // Latent map.
    std::vector<ReferencePoint> references;
    Pca2 pca;
    int pca_version = -1;

    // Model (UI-thread view; the model object itself lives on the worker).
    std::shared_ptr<std::unique_ptr<Temos>> worker_model = std::make_shared<std::unique_ptr<Temos>>();
    bool model_ready = false;
    std::string model_load_error;  // why the last model load failed ("" while none failed)
    std::string model_dir, model_kind, model_summary;
    double model_load_seconds = 0;
    bool model_is_glove = false;

    // What the viewport texture shows; the 3D pass is skipped when nothing in it changed (the
    // motion advances at 12.5 fps, the window redraws at 60: most frames reuse the texture).
    std::vector<float> drawn_signature;
    ImVec2 viewport_origin, viewport_size;  // where the 3D picture is in the window (scripts report it)
    bool drew_3d = false;  // this frame ran the 3D pass

    // Scene cache: prepared motions by sample id.
    std::map<int, SceneMotion> prepared;
    int prepared_version = -1;
    SceneOptions scene_options;
    bool clean_feet_on = false;

    // Messages.
    std::string error_message;
    double error_time = 0;
    std::string info_message;
    double info_time = 0;

    // Timing.
    double last_frame_time = 0;
    double frame_ms = 0;
    double generate_submitted_at = 0;
    bool awaiting_first_frame = false;
    double last_enter_to_frame_ms = -1;

    // Script.
    std::vector<GuiScriptCommand> script;
    size_t script_pc = 0;
    int script_wait_frames = 0;
    bool script_wait_idle = false;
    double script_deadline = 0;
    int script_after_idle_frames = 0;
    std::string pending_screenshot;
    bool script_failed = false;
    int sweep_remaining = 0;
    int sweep_total = 0;
    double sweep_started = 0;
    BenchFigures figures;

    explicit Impl(const GuiStart& p) : params(p), scripted(!p.gui_script.empty()), bench(p.bench) {}

    void set_error(const std::string& m) {
        error_message = m;
        error_time = scripted ? 0.0 : now_seconds();
        if (scripted) std::fprintf(stderr, "temos-viz (gui): %s\n", m.c_str());
    }
    void set_info(const std::string& m) {
        info_message = m;
        info_time = scripted ? 0.0 : now_seconds();
    }
    bool show_timings() const { return !scripted || bench; }

    // ----------------------------------------------------------------------------------------
    // [SECTION] Lifecycle: window, ImGui, settings
    // ----------------------------------------------------------------------------------------
    void init() {
        // A bad script fails before a window opens (exit 2, like any bad input).
        if (scripted) script = parse_gui_script(read_file(params.gui_script), params.gui_script);
        if (!scripted) {
            settings_folder = settings_dir();
            std::string err;
            settings = load_settings(settings_folder, &err);
            if (!err.empty()) set_error(err);
        }
        const GuiSettings& s = settings;
        prompt = s.request.text;
        duration_seconds = s.request.duration_seconds;
        num_samples = s.request.samples;
        seed = s.request.seed;
        fact = s.request.fact;
        mean_latent = s.request.mean;
        scene_options.layout = s.layout_row ? SceneLayout::kRow : SceneLayout::kOverlay;
        scene_options.foot_contact = s.show_contacts;
        scene_options.trajectory = s.show_trajectory;
        clean_feet_on = s.clean_feet;
        camera.mode = s.follow_root ? CameraMode::kFollow : CameraMode::kAuto;
        timeline.set_speed(s.speed);
        timeline.set_loop(s.loop);
        interp_a = {s.interp_a_file, s.interp_a};
        interp_b = {s.interp_b_file, s.interp_b};
        interp_method = s.interp_method;
        interp_latent = s.interp_latent;
        strip_steps = s.strip_steps;
        // Command-line generation flags override the remembered ones.
        if (!params.texts.empty()) prompt = params.texts[0];
        if (params.samples != 1 || scripted) num_samples = params.samples;
        if (params.seed != 0 || scripted) seed = params.seed;
        if (params.fact != 1.0 || scripted) fact = static_cast<float>(params.fact);
        if (params.mean) mean_latent = true;
        if (params.duration_seconds > 0) duration_seconds = params.duration_seconds;
        if (scripted) {
            prompt.clear();
            duration_seconds = kTemosDefaultSeconds;
            timeline.pause();  // screenshots must not depend on how long a frame took
        }

        WindowOptions wo;
        // A given size wins; otherwise the size the window had when it was last closed.
        wo.width = params.width > 0 ? params.width : settings.window_width;
        wo.height = params.height > 0 ? params.height : settings.window_height;
        wo.vsync = !bench;
        window = GlfwContext::open(wo);
        load_gl_functions(window->proc_loader());
        gl_renderer = gl_renderer_string();
        if (scripted) std::printf("gui-script: gl: %s\n", gl_renderer.c_str());
        renderer = std::make_unique<SceneRenderer>();

        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGuiIO& io = ImGui::GetIO();
        // No keyboard navigation: Space and the arrow keys belong to the timeline.
        if (scripted) {
            io.IniFilename = nullptr;  // a script never reads or writes the user's layout
        } else {
            std::error_code ec;
            fs::create_directories(settings_folder, ec);
            ini_path = settings_folder + "/imgui.ini";
            io.IniFilename = ini_path.c_str();
        }
        apply_style();
        ImGui_ImplGlfw_InitForOpenGL(window->window(), true);
        ImGui_ImplOpenGL3_Init("#version 330 core");
        window->set_drop_handler([this](const std::vector<std::string>& paths) {
            for (const std::string& p : paths) request_import(p);
        });

        for (const std::string& f : params.motion_files) request_import(f);
        default_dir = default_model_dir();
        // --model wins; then the model last loaded in the window, while it still exists.
        std::error_code ec;
        const bool remembered = !settings.model_dir.empty() && fs::exists(settings.model_dir + "/config.json", ec);
        std::string dir = !params.model_dir.empty() ? params.model_dir : remembered ? settings.model_dir : "";
        if (dir.empty()) dir = default_dir;
        if (dir.empty())
            set_error("no default model found: load a model bundle with File > Load model... (or start with --model DIR)");
        else
            request_model_load(dir);
        // `temos-viz --text "..."` opens the window with that prompt generated; `--interpolate A B`
        // fills the interpolation panel (each end a motion file when such a file exists).
        if (!scripted && !params.interpolate.empty() && params.interpolate.size() == 2) {
            std::error_code e2;
            interp_a = {fs::is_regular_file(params.interpolate[0], e2), params.interpolate[0]};
            interp_b = {fs::is_regular_file(params.interpolate[1], e2), params.interpolate[1]};
            request_interp_alpha();
        }
        if (!scripted && !params.texts.empty() && !dir.empty()) request_generate();
        last_frame_time = now_seconds();
    }

    void save() {
        if (scripted) return;
        settings.request = current_request();
        settings.layout_row = scene_options.layout == SceneLayout::kRow;
        settings.show_contacts = scene_options.foot_contact;
        settings.clean_feet = clean_feet_on;
        settings.show_trajectory = scene_options.trajectory;
        settings.follow_root = camera.mode == CameraMode::kFollow;
        settings.speed = timeline.speed();
        settings.loop = timeline.loop();
        settings.interp_a = interp_a.value;
        settings.interp_a_file = interp_a.is_file;
        settings.interp_b = interp_b.value;
        settings.interp_b_file = interp_b.is_file;
        settings.interp_method = interp_method;
        settings.interp_latent = interp_latent;
        settings.strip_steps = strip_steps;
        settings.last_dir = dialog.dir().empty() ? settings.last_dir : dialog.dir();
        window->window_size(&settings.window_width, &settings.window_height);
        try {
            save_settings(settings_folder, settings);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "temos-viz: could not save settings: %s\n", e.what());
        }
    }

    void shutdown() {
        save();
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
        renderer.reset();
    }

    PromptRequest current_request() const {
        return PromptRequest{prompt, duration_seconds, num_samples, seed, fact, mean_latent};
    }

    int frames_for_duration() const {
        return std::clamp(static_cast<int>(std::lround(duration_seconds * kTemosFps)), 1, kTemosMaxFrames);
    }

    // ----------------------------------------------------------------------------------------
    // [SECTION] Model requests (worker jobs)
    // ----------------------------------------------------------------------------------------
    // Every job captures what it needs by value, plus the worker-side model holder; it returns a
    // closure that changes UI state. Model state is reached only through `holder`, on the worker.

    void request_model_load(const std::string& dir) {
        model_load_error.clear();
        auto holder = worker_model;
        submit("model", "loading model", [holder, dir](const JobContext& ctx) {
            ctx.set_progress(-1, "reading " + dir);
            TemosParams tp = temos_default_params();
            tp.threads = 1;  // one core for the network, one for the window (2-core machines)
            std::unique_ptr<Temos> model = Temos::load(dir, tp);
            const BundleConfig cfg = model->config();
            const std::string summary = model->summary();
            const double seconds = model->load_seconds();
            const bool glove = cfg.text_encoder.kind == TextEncoderKind::kGlove;
            // Reference sentences of the latent map: the training phrasings for our own (GloVe)
            // bundles, typical KIT sentences otherwise; encoded in one batch.
            std::vector<std::string> texts;
            if (glove) {
                const std::vector<std::string>& styles = known_styles();
                const std::string style =
                    std::find(styles.begin(), styles.end(), "normal") != styles.end() ? "normal" : styles.front();
                for (const std::string& content : known_contents()) {
                    std::vector<std::string> s = all_sentences(content, style, PhrasingSet::kTrain);
                    if (!s.empty()) texts.push_back(s.front());
                }
            } else {
                texts = kit_reference_sentences();
            }
            ctx.set_progress(-1, "encoding reference sentences");
            std::vector<ReferencePoint> refs;
            for (const EncodedText& e : model->encode_texts(texts)) refs.push_back({e.text, e.latent.mu});
            std::set<std::string> vocab;
            if (glove)
                for (const std::string& w : sentence_vocabulary()) vocab.insert(w);
            *holder = std::move(model);
            return std::function<void(Impl&)>([=](Impl& app) {
                app.model_ready = true;
                app.model_dir = dir;
                app.model_kind = text_encoder_kind_name(cfg.text_encoder.kind);
                app.model_summary = summary;
                app.model_load_seconds = seconds;
                app.model_is_glove = glove;
                app.references = refs;
                app.training_vocabulary = vocab;
                app.interp_cache.clear();
                // Latents of another model live in another space: off the map.
                for (int i = 0; i < app.samples.size(); ++i) app.samples[i].latent.clear();
                app.samples_changed();
                app.pca_version = -1;
                app.tokens_for.clear();
                if (!app.scripted && dir != app.default_dir) app.settings.model_dir = dir;
                app.set_info("model loaded: " + app.model_kind);
                app.window->set_title("temos-viz - " + (dir == app.default_dir ? std::string("default model") : dir));
            });
        });
    }

    // The worker's closures take the Impl; RequestWorker stores plain void() closures.
    template <typename F>
    std::uint64_t submit(const std::string& lane, const std::string& label, F job) {
        return worker.submit(lane, label, [this, job](const JobContext& ctx) -> ApplyFn {
            auto apply = job(ctx);
            return [this, apply] { apply(*this); };
        });
    }

    void request_tokens() {
        if (!model_ready || prompt == tokens_for) return;
        tokens_for = prompt;
        const std::string text = prompt;
        auto holder = worker_model;
        submit("tokens", "tokenizing", [holder, text](const JobContext&) {
            std::set<std::string> unknown;
            if (*holder && !normalise_prompt(text).empty()) {
                const TextTokens t = (*holder)->tokenize(text);
                for (const std::string& w : t.unknown_words) unknown.insert(normalise_prompt(w));
            }
            return std::function<void(Impl&)>([text, unknown](Impl& app) {
                if (app.prompt == text) app.unknown_words = unknown;
            });
        });
    }

    void request_generate() {
        if (normalise_prompt(prompt).empty()) {
            set_error("type a sentence first (e.g. \"a person walks forward\")");
            return;
        }
        if (!model_ready && worker.latest("model") == 0) {
            set_error("no model loaded: File > Load model...");
            return;
        }
        const PromptRequest req = current_request();
        const int frames = frames_for_duration();
        settings.history.push(req);
        last_generated_text = req.text;
        generate_submitted_at = now_seconds();
        auto holder = worker_model;
        const std::string label = format("generating %d sample%s", req.mean ? 1 : req.samples, req.samples == 1 || req.mean ? "" : "s");
        submit("generate", label, [holder, req, frames](const JobContext& ctx) {
            if (!*holder) throw std::runtime_error("the model failed to load; load another with File > Load model...");
            Temos& model = **holder;
            ctx.set_progress(0.1f, "encoding text");
            const EncodedText enc = model.encode_text(req.text);
            if (ctx.superseded()) return std::function<void(Impl&)>([](Impl&) {});
            SampleOptions so;
            so.samples = req.mean ? 1 : req.samples;
            so.seed = req.seed;
            so.fact = req.fact;
            so.mean = req.mean;
            std::vector<std::vector<float>> latents = model.sample_latents(enc.latent, so);
            ctx.set_progress(0.4f, "decoding");
            std::vector<Motion> motions = model.decode(latents, frames);
            for (size_t i = 0; i < motions.size(); ++i) {
                Motion& m = motions[i];
                m.label = "#" + std::to_string(i + 1);
                m.provenance.source = "text";
                m.provenance.text = req.text;
                m.provenance.seed = req.mean ? -1 : req.seed;
                m.provenance.fact = req.fact;
                m.provenance.sample_index = static_cast<int>(i);
            }
            std::set<std::string> unknown;
            for (const std::string& w : enc.tokens.unknown_words) unknown.insert(normalise_prompt(w));
            return std::function<void(Impl&)>([req, motions, latents, unknown](Impl& app) mutable {
                std::vector<long long> seeds(motions.size(), req.mean ? -1 : req.seed);
                app.samples.replace(SampleOrigin::kGenerated, std::move(motions), std::move(latents), seeds);
                app.samples_changed();
                app.timeline.set_length(app.samples.max_visible_frames(), kTemosFps);
                if (app.prompt == req.text) {
                    app.unknown_words = unknown;
                    app.tokens_for = req.text;
                }
                app.awaiting_first_frame = true;
            });
        });
    }

    InterpChoice interp_choice() const {
        InterpChoice c;
        c.method = interp_method;
        c.latent = interp_latent;
        c.fact = fact;
        c.seed = seed;
        c.frames = frames_for_duration();
        return c;
    }

    // The endpoints' encodings already in the cache, copied for a worker job (the cache belongs to
    // the UI thread).
    struct CachedEndpoints {
        std::optional<LatentDistribution> a, b;
    };
    CachedEndpoints cached_endpoints(const InterpEndpoint& a, const InterpEndpoint& b) const {
        CachedEndpoints c;
        if (const LatentDistribution* ca = interp_cache.find_encoding(a)) c.a = *ca;
        if (const LatentDistribution* cb = interp_cache.find_encoding(b)) c.b = *cb;
        return c;
    }

    // Encodes whatever endpoint is not cached yet, on the worker. Returns the two distributions.
    static std::pair<LatentDistribution, LatentDistribution> endpoint_latents(
        Temos& model, const InterpEndpoint& a, const InterpEndpoint& b, const CachedEndpoints& cached) {
        auto encode = [&model](const InterpEndpoint& e) {
            LatentGaussian g;
            if (e.is_file) g = model.encode_motion(load_motion_file(e.value));
            else g = model.encode_text(e.value).latent;
            return LatentDistribution{g.mu, g.sigma};
        };
        return {cached.a ? *cached.a : encode(a), cached.b ? *cached.b : encode(b)};
    }

    // The eps shared by both ends in the shared-eps mode: the model's own draw for the seed (the
    // same rows the CLI's --interpolate uses), taken from a unit Gaussian.
    static Latent shared_eps(Temos& model, long long seed) {
        LatentGaussian unit;
        unit.mu.assign(static_cast<size_t>(model.latent_dim()), 0.0f);
        unit.sigma.assign(static_cast<size_t>(model.latent_dim()), 1.0f);
        unit.logvar.assign(static_cast<size_t>(model.latent_dim()), 0.0f);
        SampleOptions so;
        so.samples = 1;
        so.seed = seed;
        so.fact = 1.0;
        return model.sample_latents(unit, so).front();
    }

    bool interp_ready() {
        if (interp_a.empty() || interp_b.empty()) {
            interp_status = "give both ends (a sentence or a motion file)";
            return false;
        }
        if (!model_ready && worker.latest("model") == 0) {
            interp_status = "no model loaded";
            return false;
        }
        return true;
    }

    void show_interp_motion(const Motion& m, const Latent& z) {
        samples.replace(SampleOrigin::kInterpolation, {m}, {z});
        samples_changed();
        timeline.set_length(samples.max_visible_frames(), kTemosFps);
    }

    void request_interp_alpha() {
        if (!interp_ready()) return;
        const InterpChoice choice = interp_choice();
        const float alpha = interp_alpha;
        if (const Motion* m = interp_cache.find_decoded(interp_a, interp_b, choice, alpha)) {
            // The latent is only for the map, which draws the mean path: recompute that point.
            Latent z;
            const LatentDistribution* ea = interp_cache.find_encoding(interp_a);
            const LatentDistribution* eb = interp_cache.find_encoding(interp_b);
            if (ea && eb) z = interpolate_between(*ea, *eb, alpha, choice.method, InterpLatent::kMean, {}, choice.fact);
            show_interp_motion(*m, z);
            interp_status = format("alpha %.3f (cached)", alpha);
            return;
        }
        requested_alpha = alpha;
        const InterpEndpoint a = interp_a, b = interp_b;
        const CachedEndpoints cached = cached_endpoints(a, b);
        auto holder = worker_model;
        submit("interp", format("interpolating at %.2f", alpha), [=](const JobContext&) {
            if (!*holder) throw std::runtime_error("no model loaded");
            Temos& model = **holder;
            const double t0 = now_seconds();
            const auto ends = endpoint_latents(model, a, b, cached);
            const LatentDistribution da = ends.first, db = ends.second;
            const Latent eps = choice.latent == InterpLatent::kSharedEps ? shared_eps(model, choice.seed) : Latent{};
            const Latent z = interpolate_between(da, db, alpha, choice.method, choice.latent, eps, choice.fact);
            Motion m = model.decode({z}, choice.frames).front();
            m.label = format("A>B %.2f", alpha);
            m.provenance.source = "interpolation";
            m.provenance.text = (a.is_file ? fs::path(a.value).filename().string() : a.value) + " -> " +
                                (b.is_file ? fs::path(b.value).filename().string() : b.value);
            m.provenance.seed = choice.latent == InterpLatent::kSharedEps ? choice.seed : -1;
            m.provenance.fact = choice.fact;
            const double ms = (now_seconds() - t0) * 1000.0;
            return std::function<void(Impl&)>([=](Impl& app) {
                app.interp_cache.store_encoding(a, da);
                app.interp_cache.store_encoding(b, db);
                app.interp_cache.store_decoded(a, b, choice, alpha, m);
                if (app.requested_alpha == alpha) app.requested_alpha = -1;
                app.show_interp_motion(m, z);
                app.interp_status = app.show_timings() ? format("alpha %.3f decoded in %.0f ms", alpha, ms)
                                                       : format("alpha %.3f decoded", alpha);
                if (app.sweep_remaining > 0) app.sweep_step();
            });
        });
    }

    void request_strip() {
        if (!interp_ready()) return;
        const InterpChoice choice = interp_choice();
        const int k = strip_steps;
        const InterpEndpoint a = interp_a, b = interp_b;
        const CachedEndpoints cached = cached_endpoints(a, b);
        auto holder = worker_model;
        submit("interp", format("decoding a strip of %d", k), [=](const JobContext& ctx) {
            if (!*holder) throw std::runtime_error("no model loaded");
            Temos& model = **holder;
            const auto ends = endpoint_latents(model, a, b, cached);
            const LatentDistribution da = ends.first, db = ends.second;
            const Latent eps = choice.latent == InterpLatent::kSharedEps ? shared_eps(model, choice.seed) : Latent{};
            std::vector<Latent> zs;
            for (double alpha : interpolation_alphas(k))
                zs.push_back(interpolate_between(da, db, static_cast<float>(alpha), choice.method, choice.latent, eps, choice.fact));
            ctx.set_progress(0.3f, "decoding");
            std::vector<Motion> ms = model.decode(zs, choice.frames);  // one batch
            const std::vector<double> alphas = interpolation_alphas(k);
            for (size_t i = 0; i < ms.size(); ++i) {
                ms[i].label = format("%.2f", alphas[i]);
                ms[i].provenance.source = "interpolation";
                ms[i].provenance.text = a.value + " -> " + b.value;
                ms[i].provenance.sample_index = static_cast<int>(i);
            }
            return std::function<void(Impl&)>([=](Impl& app) {
                app.interp_cache.store_encoding(a, da);
                app.interp_cache.store_encoding(b, db);
                for (size_t i = 0; i < ms.size(); ++i)
                    app.interp_cache.store_decoded(a, b, choice, static_cast<float>(alphas[i]), ms[i]);
                app.samples.replace(SampleOrigin::kInterpolation, ms, zs);
                // A strip is read as a row of its own: the other samples step aside (their
                // checkboxes bring them back).
                for (int i = 0; i < app.samples.size(); ++i)
                    if (app.samples[i].origin != SampleOrigin::kInterpolation) app.samples[i].visible = false;
                app.scene_options.layout = SceneLayout::kRow;
                app.samples_changed();
                app.timeline.set_length(app.samples.max_visible_frames(), kTemosFps);
                app.interp_status = format("strip of %d decoded in one batch", static_cast<int>(ms.size()));
            });
        });
    }

    void request_decode_latent(const Latent& z, const std::string& label) {
        auto holder = worker_model;
        const int frames = frames_for_duration();
        submit("latent", "decoding a latent", [=](const JobContext&) {
            if (!*holder) throw std::runtime_error("no model loaded");
            Motion m = (*holder)->decode({z}, frames).front();
            m.label = label;
            m.provenance.source = "latent";
            m.provenance.text = label;
            return std::function<void(Impl&)>([=](Impl& app) {
                app.samples.replace(SampleOrigin::kLatentPoint, {m}, {z});
                app.samples_changed();
                app.timeline.set_length(app.samples.max_visible_frames(), kTemosFps);
            });
        });
    }

    void request_import(const std::string& path) {
        auto holder = worker_model;
        submit("import", "importing " + fs::path(path).filename().string(), [=](const JobContext&) {
            Motion m = load_motion_file(path);
            Latent z;
            std::string note;
            if (*holder) {
                try {
                    z = (*holder)->encode_motion(m).mu;  // places the file on the latent map
                } catch (const std::exception& e) {
                    note = std::string(" (not encoded: ") + e.what() + ")";
                }
            }
            return std::function<void(Impl&)>([=](Impl& app) {
                app.samples.add(SampleOrigin::kImported, m, z);
                app.samples_changed();
                app.timeline.set_length(app.samples.max_visible_frames(), kTemosFps);
                app.set_info("imported " + path + format(" (%d frames)", m.frames()) + note);
            });
        });
    }

    void request_export(const std::string& path) {
        std::vector<Motion> motions;
        for (int i : samples.selected_indices()) motions.push_back(shown_motion(samples[i].motion));
        if (motions.empty()) {
            set_error("nothing to export: tick the samples to export in the Samples list");
            return;
        }
        submit("export", "exporting " + fs::path(path).filename().string(), [=](const JobContext&) {
            export_motions_to_file(path, motions, ExportFileOptions{});
            return std::function<void(Impl&)>([=](Impl& app) {
                app.set_info(format("exported %d motion%s to ", static_cast<int>(motions.size()), motions.size() == 1 ? "" : "s") + path);
            });
        });
    }

    void snapshot(const std::string& path) {
        try {
            write_png(path, viewport_target.read());
            set_info("snapshot saved to " + path);
        } catch (const std::exception& e) {
            set_error(e.what());
        }
    }

    void apply_completions() {
        for (Completion& c : worker.take_completed()) {
            if (!c.error.empty()) {
                if (c.lane == "interp") requested_alpha = -1;
                if (c.lane == "model") {
                    model_ready = false;
                    model_load_error = c.error;  // the header shows it until the next load
                }
                set_error(c.label + ": " + c.error);
                if (scripted) script_failed = true;
                continue;
            }
            try {
                c.apply();
            } catch (const std::exception& e) {
                set_error(c.label + ": " + e.what());
            }
        }
    }

    // ----------------------------------------------------------------------------------------
    // [SECTION] Scene: samples -> renderer input
    // ----------------------------------------------------------------------------------------
    void samples_changed() { ++samples_version; }

    // What the viewport draws and export writes: the sample, with its planted feet locked when
    // "Clean feet" is on (the samples themselves stay raw model output).
    Motion shown_motion(const Motion& m) const { return clean_feet_on ? clean_feet(m) : m; }
    void set_clean_feet(bool on) {
        clean_feet_on = on;
        prepared.clear();
        samples_changed();
    }

    Scene build_scene() {
        if (prepared_version != samples_version) {
            std::map<int, SceneMotion> next;
            for (const Sample& s : samples.all()) {
                auto it = prepared.find(s.id);
                if (it != prepared.end()) next.emplace(s.id, std::move(it->second));
                else if (s.motion.frames() > 0) next.emplace(s.id, prepare_scene_motion(shown_motion(s.motion)));
            }
            prepared = std::move(next);
            prepared_version = samples_version;
        }
        Scene scene;
        scene.options = scene_options;
        const int shown = static_cast<int>(samples.visible_indices().size());
        for (const Sample& s : samples.all()) {
            auto it = prepared.find(s.id);
            if (it == prepared.end()) continue;
            SceneMotion m = it->second;
            m.visible = s.visible;
            m.tint = s.colour;
            // A single motion keeps the paper's chain colours; several get their list colour.
            m.tint_strength = shown > 1 ? 0.6f : 0.0f;
            m.label = shown > 1 ? s.motion.label : "";
            scene.motions.push_back(std::move(m));
        }
        // The frame index, not the raw clock, so the renderer's rounding shows exactly frame().
        scene.time = timeline.frame() / static_cast<double>(kTemosFps);
        return scene;
    }

    // ----------------------------------------------------------------------------------------
    // [SECTION] Panels
    // ----------------------------------------------------------------------------------------
    void open_import_dialog() {
        dialog.open_file("import", "Import a motion", settings.last_dir, {".bvh", ".npy", "_fke.csv"});
    }
    void open_export_dialog() {
        dialog.save_file("export", "Export selected samples", settings.last_dir, export_default_name(".glb"),
                         {".glb", ".gltf", ".bvh", ".npy"});
    }
    void open_snapshot_dialog() {
        dialog.save_file("snapshot", "Save a PNG snapshot of the viewport", settings.last_dir, export_default_name(".png"), {".png"});
    }
    void open_model_dialog() {
        dialog.open_file("model", "Load a model bundle (choose its config.json)", model_dir.empty() ? settings.last_dir : model_dir,
                         {"config.json"});
    }
    std::string export_default_name(const std::string& ext) const {
        std::string base = last_generated_text.empty() ? "temos-viz" : normalise_prompt(last_generated_text);
        for (char& c : base)
            if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
        if (base.size() > 40) base.resize(40);
        return base + ext;
    }

    void handle_dialog() {
        if (!dialog.draw()) return;
        settings.last_dir = dialog.dir();
        const std::string& path = dialog.result();
        if (dialog.purpose() == "import") request_import(path);
        else if (dialog.purpose() == "export") request_export(path);
        else if (dialog.purpose() == "snapshot") snapshot(path);
        else if (dialog.purpose() == "model") request_model_load(fs::path(path).parent_path().string());
        else if (dialog.purpose() == "interp_a") interp_a = {true, path};
        else if (dialog.purpose() == "interp_b") interp_b = {true, path};
    }

    void draw_menu_bar() {
        if (!ImGui::BeginMainMenuBar()) return;
        if (ImGui::BeginMenu("File")) {
            if (ImGui::MenuItem("Import motion...", "Ctrl+O")) open_import_dialog();
            if (ImGui::MenuItem("Export selected...", "Ctrl+E")) open_export_dialog();
            if (ImGui::MenuItem("Snapshot viewport...", "F12")) open_snapshot_dialog();
            ImGui::Separator();
            if (ImGui::MenuItem("Load model...")) open_model_dialog();
            if (ImGui::MenuItem("Use the default model", nullptr, false, !default_dir.empty())) request_model_load(default_dir);
            ImGui::Separator();
            if (ImGui::MenuItem("Remove imported files")) {
                samples.replace(SampleOrigin::kImported, {});
                samples_changed();
            }
            if (ImGui::MenuItem("Quit", "Ctrl+Q")) window->request_close();
            ImGui::EndMenu();
        }
        if (ImGui::BeginMenu("View")) {
            bool row = scene_options.layout == SceneLayout::kRow;
            if (ImGui::MenuItem("Samples in a row", "R", &row)) scene_options.layout = row ? SceneLayout::kRow : SceneLayout::kOverlay;
            bool follow = camera.mode == CameraMode::kFollow;
            if (ImGui::MenuItem("Follow the root", "F", &follow)) set_follow(follow);
            ImGui::MenuItem("Foot contacts", "C", &scene_options.foot_contact);
            bool clean = clean_feet_on;
            if (ImGui::MenuItem("Clean feet (lock planted feet)", nullptr, &clean)) set_clean_feet(clean);
            ImGui::MenuItem("Trajectories", "T", &scene_options.trajectory);
            ImGui::MenuItem("Ground grid", nullptr, &scene_options.grid);
            ImGui::MenuItem("Labels", nullptr, &scene_options.labels);
            ImGui::Separator();
            if (ImGui::MenuItem("Camera: frame all", "1")) set_preset(CameraMode::kAuto);
            if (ImGui::MenuItem("Camera: front", "2")) set_preset(CameraMode::kFront);
            if (ImGui::MenuItem("Camera: side", "3")) set_preset(CameraMode::kSide);
            if (ImGui::MenuItem("Camera: top", "4")) set_preset(CameraMode::kTop);
            ImGui::EndMenu();
        }
        if (ImGui::BeginMenu("Help")) {
            ImGui::TextUnformatted(
                "Enter        generate (in the prompt box)\n"
                "Space        play / pause\n"
                "Left/Right   previous / next frame (Shift: 10)\n"
                "Home/End     first / last frame\n"
                "+ / -        playback speed\n"
                "L            loop on/off\n"
                "R            samples overlaid / in a row\n"
                "F            follow the root\n"
                "C / T        foot contacts / trajectories\n"
                "1 2 3 4      camera: frame all, front, side, top\n"
                "G            generate again with a new seed\n"
                "Mouse        left drag: orbit, right/middle drag: pan,\n"
                "             wheel: zoom, double click: frame all\n"
                "Ctrl+O / Ctrl+E / F12   import / export / snapshot\n"
                "Drop BVH/NPY files on the window to import them");
            ImGui::Separator();
            ImGui::TextDisabled("OpenGL: %s", gl_renderer.c_str());
            ImGui::EndMenu();
        }
        // Right side of the bar: frame time, as a tool's status rather than a debug overlay.
        if (show_timings()) {
            const std::string t = format("%.1f ms/frame", frame_ms);
            ImGui::SameLine(ImGui::GetWindowWidth() - ImGui::CalcTextSize(t.c_str()).x - 16);
            ImGui::TextDisabled("%s", t.c_str());
        }
        ImGui::EndMainMenuBar();
    }

    static void wrapped(const ImVec4& colour, const std::string& text) {
        ImGui::PushStyleColor(ImGuiCol_Text, colour);
        ImGui::TextWrapped("%s", text.c_str());
        ImGui::PopStyleColor();
    }

    void draw_word_line() {
        // The prompt's words, unknown ones in red (the text encoder cannot see them), words outside
        // the training phrasings in amber (GloVe bundles know which words training used).
        const std::vector<std::string> words = prompt_words(prompt);
        if (words.empty()) return;
        bool flagged = false;
        for (const std::string& w : words)
            flagged = flagged || (tokens_for == prompt && unknown_words.count(w) > 0) ||
                      (model_is_glove && !training_vocabulary.empty() && training_vocabulary.count(w) == 0);
        if (!flagged) {
            if (tokens_for == prompt && model_ready)
                ImGui::TextDisabled("%d word%s, all known to the text encoder", static_cast<int>(words.size()), words.size() == 1 ? "" : "s");
            return;
        }
        const float max_x = ImGui::GetWindowContentRegionMax().x;
        bool first = true;
        int unknown = 0, outside = 0;
        for (const std::string& w : words) {
            const bool is_unknown = tokens_for == prompt && unknown_words.count(w) > 0;
            const bool is_outside = !is_unknown && model_is_glove && !training_vocabulary.empty() && training_vocabulary.count(w) == 0;
            unknown += is_unknown;
            outside += is_outside;
            const float wdt = ImGui::CalcTextSize(w.c_str()).x;
            if (!first) {
                ImGui::SameLine(0, 5);
                if (ImGui::GetCursorPosX() + wdt > max_x) ImGui::NewLine();
            }
            first = false;
            if (is_unknown) ImGui::TextColored(kErrorColour, "%s", w.c_str());
            else if (is_outside) ImGui::TextColored(kWarnColour, "%s", w.c_str());
            else ImGui::TextColored(kDimColour, "%s", w.c_str());
            if (ImGui::IsItemHovered() && (is_unknown || is_outside))
                ImGui::SetTooltip(is_unknown ? "unknown to the text encoder: it is ignored" : "never seen in training sentences");
        }
        if (unknown > 0)
            wrapped(kErrorColour, format("%d unknown word%s: the text encoder does not see %s.", unknown, unknown == 1 ? "" : "s",
                                         unknown == 1 ? "it" : "them"));
        if (outside > 0) wrapped(kWarnColour, "Outside the sentences the model was trained on: expect a loose match.");
    }

    void draw_prompt_panel() {
        // Model line.
        if (model_ready) {
            ImGui::TextColored(kOkColour, "Model");
            ImGui::SameLine();
            const std::string name = model_dir == default_dir ? "default" : fs::path(model_dir).filename().string();
            ImGui::TextUnformatted(name.c_str());
            ImGui::SameLine();
            ImGui::TextDisabled("%s", model_kind.c_str());
            if (ImGui::IsItemHovered())
                ImGui::SetTooltip("%s\n%s%s", model_dir.c_str(), model_summary.c_str(),
                                  show_timings() ? format("\nloaded in %.2f s", model_load_seconds).c_str() : "");
        } else if (!model_load_error.empty()) {
            ImGui::TextColored(kErrorColour, "Model not loaded");
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", model_load_error.c_str());
        } else if (worker.status().lane == "model" || worker.latest("model") != 0) {
            ImGui::TextColored(kWarnColour, "Loading the model...");
        } else {
            ImGui::TextColored(kErrorColour, "No model loaded");
        }
        ImGui::SameLine(ImGui::GetWindowContentRegionMax().x - ImGui::CalcTextSize("Load...").x - 2 * ImGui::GetStyle().FramePadding.x);
        if (ImGui::SmallButton("Load...")) open_model_dialog();
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("load another model bundle (a folder with config.json)");

        ImGui::Spacing();
        ImGui::SetNextItemWidth(-1);
        const bool enter = ImGui::InputTextWithHint("##prompt", "Describe a motion, then press Enter", &prompt,
                                                    ImGuiInputTextFlags_EnterReturnsTrue);
        if (enter) {
            request_generate();
            ImGui::SetKeyboardFocusHere(-1);  // keep typing the next variant
        }
        request_tokens();
        draw_word_line();

        ImGui::Spacing();
        const float label_w = 78;
        auto row_label = [&](const char* l) {
            ImGui::AlignTextToFramePadding();
            ImGui::TextUnformatted(l);
            ImGui::SameLine(label_w);
        };
        row_label("Duration");
        float dur = static_cast<float>(duration_seconds);
        ImGui::SetNextItemWidth(-92);
        if (ImGui::SliderFloat("##dur", &dur, 0.8f, 20.0f, "%.1f s"))
            duration_seconds = std::clamp(std::round(dur * kTemosFps), 1.0f, static_cast<float>(kTemosMaxFrames)) / kTemosFps;  // whole 12.5-fps frames
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Ctrl+click to type a value (up to %d frames)", kTemosMaxFrames);
        ImGui::SameLine();
        const int frames = frames_for_duration();
        ImGui::TextDisabled("%d frames", frames);
        if (frames < kTemosTrainedMinFrames || frames > kTemosTrainedMaxFrames)
            wrapped(kWarnColour, format("Trained on %d..%d frames: this length is outside.", kTemosTrainedMinFrames, kTemosTrainedMaxFrames));

        row_label("Samples");
        ImGui::BeginDisabled(mean_latent);
        ImGui::SetNextItemWidth(-1);
        ImGui::SliderInt("##n", &num_samples, 1, 16, mean_latent ? "1 (mean)" : "%d", ImGuiSliderFlags_AlwaysClamp);
        ImGui::EndDisabled();

        row_label("Seed");
        ImGui::SetNextItemWidth(-ImGui::CalcTextSize("Dice").x - 2 * ImGui::GetStyle().FramePadding.x - ImGui::GetStyle().ItemSpacing.x);
        ImGui::InputScalar("##seed", ImGuiDataType_S64, &seed, nullptr, nullptr, "%lld");
        ImGui::SameLine();
        if (ImGui::Button("Dice", ImVec2(-1, 0))) roll_seed();
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("new random seed (G: new seed and generate)");

        row_label("Diversity");
        ImGui::BeginDisabled(mean_latent);
        ImGui::SetNextItemWidth(-1);
        ImGui::SliderFloat("##fact", &fact, 0.0f, 3.0f, "fact %.2f");
        ImGui::EndDisabled();
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("fact: multiplier of sigma when sampling z = mu + fact * sigma * eps");
        ImGui::SetCursorPosX(label_w);
        ImGui::Checkbox("Mean latent (z = mu)", &mean_latent);

        ImGui::Spacing();
        const WorkerStatus st = worker.status();
        const bool generating = st.busy && st.lane == "generate";
        if (generating) {
            ImGui::ProgressBar(st.progress >= 0 ? st.progress : 0.5f, ImVec2(-1, 28), (st.label + "...").c_str());
        } else {
            ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.20f, 0.42f, 0.72f, 1));
            ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ImVec4(0.26f, 0.50f, 0.82f, 1));
            if (ImGui::Button("Generate", ImVec2(-1, 28))) request_generate();
            ImGui::PopStyleColor(2);
        }

        ImGui::Spacing();
        if (ImGui::CollapsingHeader("History", ImGuiTreeNodeFlags_DefaultOpen)) {
            if (settings.history.size() == 0) ImGui::TextDisabled("Prompts you generate appear here.");
            int remove = -1;
            ImGui::BeginChild("##history", ImVec2(0, std::min(120.0f, 22.0f * settings.history.size() + 4)), false);
            for (int i = 0; i < settings.history.size(); ++i) {
                const PromptRequest& r = settings.history[i];
                ImGui::PushID(i);
                if (ImGui::Selectable(r.text.c_str(), false, 0, ImVec2(ImGui::GetContentRegionAvail().x - 24, 0))) restore(r);
                if (ImGui::IsItemHovered())
                    ImGui::SetTooltip("%s\n%.1f s, %d sample%s, seed %lld, fact %.2f%s\nclick to restore", r.text.c_str(),
                                      r.duration_seconds, r.samples, r.samples == 1 ? "" : "s", r.seed, r.fact, r.mean ? ", mean" : "");
                ImGui::SameLine();
                if (ImGui::SmallButton("x")) remove = i;
                ImGui::PopID();
            }
            ImGui::EndChild();
            if (remove >= 0) settings.history.remove(remove);
        }
        if (ImGui::CollapsingHeader("Examples")) {
            for (const std::string& e : example_prompts())
                if (ImGui::Selectable(e.c_str())) {
                    prompt = e;
                    request_generate();
                }
        }
    }

    std::vector<std::string> example_prompts() const {
        std::vector<std::string> out;
        if (model_is_glove) {
            // Our own bundles: phrasings the model was trained on, a spread of actions.
            for (size_t i = 0; i < references.size() && out.size() < 8; i += std::max<size_t>(1, references.size() / 8))
                out.push_back(references[i].text);
        } else {
            for (size_t i = 0; i < 8 && i < kit_reference_sentences().size(); ++i) out.push_back(kit_reference_sentences()[i]);
        }
        return out;
    }

    void roll_seed() {
        static std::mt19937_64 rng(std::random_device{}());
        seed = static_cast<long long>(rng() % 100000);
    }

    void restore(const PromptRequest& r) {
        prompt = r.text;
        duration_seconds = r.duration_seconds;
        num_samples = r.samples;
        seed = r.seed;
        fact = r.fact;
        mean_latent = r.mean;
    }

    void draw_samples_panel() {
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
                Sample& s = samples[i];
                ImGui::PushID(s.id);
                ImGui::TableNextRow();
                ImGui::TableSetColumnIndex(0);
                ImGui::ColorButton("##c", to_imvec(s.colour), ImGuiColorEditFlags_NoTooltip, ImVec2(14, 14));
                ImGui::SameLine(0, 4);
                if (ImGui::Checkbox("##v", &s.visible)) {
                    samples_changed();
                    timeline.set_length(samples.max_visible_frames(), kTemosFps);
                }
                ImGui::TableSetColumnIndex(1);
                const std::string name = s.origin == SampleOrigin::kGenerated
                                             ? s.motion.label
                                             : s.motion.label + "  (" + sample_origin_name(s.origin) + ")";
                if (ImGui::Selectable(name.c_str(), false)) {
                    samples.toggle_solo(i);
                    samples_changed();
                }
                if (ImGui::IsItemHovered())
                    ImGui::SetTooltip("%s\n%d frames (%.2f s)%s\nclick: show only this one (again: all)",
                                      s.motion.provenance.text.empty() ? s.motion.provenance.source.c_str() : s.motion.provenance.text.c_str(),
                                      s.motion.frames(), s.motion.duration_seconds(),
                                      s.latent.empty() ? "" : "\non the latent map");
                ImGui::TableSetColumnIndex(2);
                if (s.seed >= 0) ImGui::Text("%lld", s.seed);
                else ImGui::TextDisabled("-");
                ImGui::TableSetColumnIndex(3);
                ImGui::Checkbox("##sel", &s.selected);
                ImGui::TableSetColumnIndex(4);
                if (ImGui::SmallButton("x")) remove = i;
                ImGui::PopID();
            }
            ImGui::EndTable();
        }
        if (remove >= 0) {
            samples.remove(remove);
            samples_changed();
            timeline.set_length(samples.max_visible_frames(), kTemosFps);
        }
    }

    void set_follow(bool on) {
        if (on) {
            camera = shown_camera;
            camera.mode = CameraMode::kFollow;
        } else {
            camera.mode = CameraMode::kAuto;
        }
    }

    void set_preset(CameraMode mode) {
        camera = Camera{};
        camera.mode = mode;
    }

    void draw_view_toolbar() {
        bool row = scene_options.layout == SceneLayout::kRow;
        if (ImGui::Checkbox("Row", &row)) scene_options.layout = row ? SceneLayout::kRow : SceneLayout::kOverlay;
        ImGui::SameLine();
        bool follow = camera.mode == CameraMode::kFollow;
        if (ImGui::Checkbox("Follow", &follow)) set_follow(follow);
        ImGui::SameLine();
        ImGui::Checkbox("Contacts", &scene_options.foot_contact);
        ImGui::SameLine();
        bool clean = clean_feet_on;
        if (ImGui::Checkbox("Clean feet", &clean)) set_clean_feet(clean);
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("Lock planted feet in place (two-bone IK on the legs); shown and exported.\n"
                              "Off: the raw model output.");
        ImGui::SameLine();
        ImGui::Checkbox("Paths", &scene_options.trajectory);
        ImGui::SameLine(0, 18);
        const struct {
            const char* name;
            CameraMode mode;
        } presets[] = {{"All", CameraMode::kAuto}, {"Front", CameraMode::kFront}, {"Side", CameraMode::kSide}, {"Top", CameraMode::kTop}};
        for (const auto& p : presets) {
            const bool active = camera.mode == p.mode;
            if (active) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyle().Colors[ImGuiCol_ButtonActive]);
            if (ImGui::SmallButton(p.name)) set_preset(p.mode);
            if (active) ImGui::PopStyleColor();
            ImGui::SameLine();
        }
        ImGui::NewLine();
    }

    void draw_viewport() {
        draw_view_toolbar();
        ImVec2 size = ImGui::GetContentRegionAvail();
        size.x = std::max(size.x, 16.0f);
        size.y = std::max(size.y, 16.0f);
        const ImVec2 origin = ImGui::GetCursorScreenPos();
        viewport_origin = origin;
        viewport_size = size;
        const int w = static_cast<int>(size.x), h = static_cast<int>(size.y);
        const std::vector<float> signature = viewport_signature(w, h);
        if (signature == drawn_signature && viewport_target.width() == w && viewport_target.height() == h) {
            ImGui::Image(viewport_target.texture_id(), size, ImVec2(0, 1), ImVec2(1, 0));
            handle_viewport_mouse(size);
            draw_viewport_overlays(origin, size);
            return;
        }
        drawn_signature = signature;
        drew_3d = true;
        Scene scene = build_scene();
        viewport_target.bind(w, h);
        const double r0 = bench ? (glFinish(), now_seconds()) : 0.0;
        try {
            if (!scene.motions.empty() && !samples.visible_indices().empty()) {
                shown_camera = renderer->render(scene, camera, w, h);
            } else {
                // The empty stage: the same ground and background, no bodies.
                Scene empty;
                empty.options = scene_options;
                shown_camera = renderer->render(empty, camera, w, h);
            }
        } catch (const std::exception& e) {
            set_error(std::string("render: ") + e.what());
        }
        if (bench && !samples.empty()) {
            glFinish();
            figures.viewport_ms.push_back((now_seconds() - r0) * 1000.0);
        }
        ViewportTarget::unbind();
        ImGui::Image(viewport_target.texture_id(), size, ImVec2(0, 1), ImVec2(1, 0));
        handle_viewport_mouse(size);
        draw_viewport_overlays(origin, size);
    }

    // Everything the 3D picture depends on, flattened.
    std::vector<float> viewport_signature(int w, int h) const {
        const Camera& c = camera;
        const SceneOptions& o = scene_options;
        return {static_cast<float>(w), static_cast<float>(h), static_cast<float>(timeline.frame()),
                static_cast<float>(samples_version), static_cast<float>(c.mode), c.azimuth_deg, c.elevation_deg,
                c.distance, c.target.x, c.target.y, c.target.z, static_cast<float>(c.auto_target), c.fov_y_deg,
                static_cast<float>(o.layout), static_cast<float>(o.foot_contact), static_cast<float>(o.trajectory),
                static_cast<float>(o.grid), static_cast<float>(o.labels)};
    }

    // Overlays: what is shown, what is running.
    void draw_viewport_overlays(const ImVec2& origin, const ImVec2& size) {
        ImDrawList* dl = ImGui::GetWindowDrawList();
        const ImU32 ink = IM_COL32(40, 42, 48, 255);
        if (samples.empty()) {
            const char* hint = model_ready                  ? "Type a sentence on the left and press Enter"
                               : !model_load_error.empty() ? "The model could not be loaded (see the message below): File > Load model..."
                               : worker.latest("model") != 0 && worker.status().lane == "model" ? "Loading the model..."
                                                                  : "No model loaded: File > Load model... (or drop a BVH/NPY file here)";
            const ImVec2 ts = ImGui::CalcTextSize(hint);
            dl->AddText(ImVec2(origin.x + (size.x - ts.x) * 0.5f, origin.y + size.y * 0.42f), ink, hint);
        } else if (!last_generated_text.empty()) {
            dl->AddText(ImVec2(origin.x + 10, origin.y + 8), ink, ("\"" + last_generated_text + "\"").c_str());
        }
        if (ImGui::IsItemHovered() && !samples.empty()) {
            const char* help = "drag: orbit   right drag: pan   wheel: zoom   double click: frame all";
            const ImVec2 ts = ImGui::CalcTextSize(help);
            dl->AddText(ImVec2(origin.x + size.x - ts.x - 10, origin.y + size.y - ts.y - 8), IM_COL32(90, 92, 100, 255), help);
        }
        const WorkerStatus st = worker.status();
        if (st.busy && st.lane != "tokens") {
            const std::string t = st.label + (st.status.empty() ? "" : ": " + st.status) +
                                  (show_timings() ? format("  %.1f s", st.seconds) : std::string());
            const ImVec2 ts = ImGui::CalcTextSize(t.c_str());
            const ImVec2 p(origin.x + size.x - ts.x - 14, origin.y + 8);
            dl->AddRectFilled(ImVec2(p.x - 6, p.y - 3), ImVec2(p.x + ts.x + 6, p.y + ts.y + 3), IM_COL32(30, 32, 38, 200), 3);
            dl->AddText(p, IM_COL32(235, 235, 240, 255), t.c_str());
        }
    }

    void handle_viewport_mouse(const ImVec2& size) {
        if (!ImGui::IsItemHovered()) return;
        ImGuiIO& io = ImGui::GetIO();
        if (ImGui::IsMouseDoubleClicked(0)) {
            set_preset(CameraMode::kAuto);
            return;
        }
        if (ImGui::IsMouseDragging(0) || ImGui::IsMouseDragging(1) || ImGui::IsMouseDragging(2)) {
            const ImVec2 d = io.MouseDelta;
            if (d.x != 0 || d.y != 0) {
                const bool following = camera.mode == CameraMode::kFollow;
                camera = shown_camera;
                if (following) camera.mode = CameraMode::kFollow;
                if (ImGui::IsMouseDragging(0) && !io.KeyShift) camera_orbit(camera, d.x, d.y);
                else camera_pan(camera, d.x, d.y, size.y);
            }
        }
        if (io.MouseWheel != 0) {
            const bool following = camera.mode == CameraMode::kFollow;
            camera = shown_camera;
            if (following) camera.mode = CameraMode::kFollow;
            camera_zoom(camera, io.MouseWheel);
        }
    }

    void draw_timeline() {
        ImGui::BeginDisabled(timeline.frames() == 0);
        draw_timeline_controls();
        ImGui::EndDisabled();
    }

    void draw_timeline_controls() {
        const float bw = 30;
        if (ImGui::Button("|<", ImVec2(bw, 0))) timeline.set_frame(0);
        ImGui::SameLine(0, 3);
        if (ImGui::Button("<", ImVec2(bw, 0))) timeline.step(-1);
        ImGui::SameLine(0, 3);
        if (ImGui::Button(timeline.playing() ? "Pause" : "Play", ImVec2(52, 0))) timeline.toggle_play();
        ImGui::SameLine(0, 3);
        if (ImGui::Button(">", ImVec2(bw, 0))) timeline.step(1);
        ImGui::SameLine(0, 3);
        if (ImGui::Button(">|", ImVec2(bw, 0))) timeline.set_frame(timeline.frames() - 1);
        ImGui::SameLine();
        const std::string readout = format("%d/%d  %.2f s", timeline.frame(), std::max(timeline.frames() - 1, 0),
                                           timeline.frame() / kTemosFps);
        const ImGuiStyle& style = ImGui::GetStyle();
        const float readout_w = ImGui::CalcTextSize("000/000  00.00 s").x;
        const float right_w = readout_w + 64 + ImGui::GetFrameHeight() + ImGui::CalcTextSize("Loop").x + 4 * style.ItemSpacing.x +
                              style.ItemInnerSpacing.x;
        ImGui::SetNextItemWidth(std::max(ImGui::GetContentRegionAvail().x - right_w, 60.0f));
        int f = timeline.frame();
        if (ImGui::SliderInt("##scrub", &f, 0, std::max(timeline.frames() - 1, 0), "")) timeline.set_frame(f);
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("frame %d of %d, %.2f s of %.2f s (12.5 fps)", timeline.frame(), timeline.frames(),
                              timeline.frame() / kTemosFps, timeline.duration());
        ImGui::SameLine();
        const float x0 = ImGui::GetCursorPosX();
        ImGui::TextUnformatted(readout.c_str());
        ImGui::SameLine(x0 + readout_w + style.ItemSpacing.x);
        ImGui::SetNextItemWidth(64);
        const std::string sp = format("x%g", timeline.speed());
        if (ImGui::BeginCombo("##speed", sp.c_str())) {
            for (float s : Timeline::kSpeeds)
                if (ImGui::Selectable(format("x%g", s).c_str(), s == timeline.speed())) timeline.set_speed(s);
            ImGui::EndCombo();
        }
        ImGui::SameLine();
        bool loop = timeline.loop();
        if (ImGui::Checkbox("Loop", &loop)) timeline.set_loop(loop);
    }

    void draw_endpoint(const char* name, InterpEndpoint& e, const char* purpose) {
        ImGui::PushID(name);
        ImGui::AlignTextToFramePadding();
        ImGui::Text("%s", name);
        ImGui::SameLine(24);
        if (e.is_file) {
            ImGui::SetNextItemWidth(-76);
            std::string shown = fs::path(e.value).filename().string();
            ImGui::InputText("##file", &shown, ImGuiInputTextFlags_ReadOnly);
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", e.value.c_str());
            ImGui::SameLine(0, 3);
            if (ImGui::Button("...", ImVec2(26, 0)))
                dialog.open_file(purpose, "Interpolation end: a motion file", settings.last_dir, {".bvh", ".npy", "_fke.csv"});
        } else {
            ImGui::SetNextItemWidth(-46);
            if (ImGui::InputTextWithHint("##text", "a sentence", &e.value, ImGuiInputTextFlags_EnterReturnsTrue)) request_interp_alpha();
        }
        ImGui::SameLine(0, 3);
        if (ImGui::Button(e.is_file ? "text" : "file", ImVec2(40, 0))) {
            e.is_file = !e.is_file;
            e.value.clear();
            if (e.is_file)
                dialog.open_file(purpose, "Interpolation end: a motion file", settings.last_dir, {".bvh", ".npy", "_fke.csv"});
        }
        if (ImGui::IsItemHovered()) ImGui::SetTooltip(e.is_file ? "use a sentence instead" : "use a motion file instead");
        ImGui::PopID();
    }

    void draw_interpolation_panel() {
        draw_endpoint("A", interp_a, "interp_a");
        draw_endpoint("B", interp_b, "interp_b");
        ImGui::Spacing();
        ImGui::SetNextItemWidth(-1);
        if (ImGui::SliderFloat("##alpha", &interp_alpha, 0.0f, 1.0f, "alpha %.2f", ImGuiSliderFlags_AlwaysClamp)) request_interp_alpha();
        int method = interp_method == InterpMethod::kSpherical;
        ImGui::AlignTextToFramePadding();
        ImGui::TextDisabled("Path");
        ImGui::SameLine(60);
        ImGui::RadioButton("linear", &method, 0);
        ImGui::SameLine();
        ImGui::RadioButton("spherical", &method, 1);
        int latent = interp_latent == InterpLatent::kSharedEps;
        ImGui::AlignTextToFramePadding();
        ImGui::TextDisabled("Latent");
        ImGui::SameLine(60);
        ImGui::RadioButton("mean", &latent, 0);
        ImGui::SameLine();
        ImGui::RadioButton("shared eps", &latent, 1);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("both ends sampled with ONE eps (seed and fact of the prompt panel)");
        const InterpMethod new_method = method ? InterpMethod::kSpherical : InterpMethod::kLinear;
        const InterpLatent new_latent = latent ? InterpLatent::kSharedEps : InterpLatent::kMean;
        if (new_method != interp_method || new_latent != interp_latent) {
            interp_method = new_method;
            interp_latent = new_latent;
            request_interp_alpha();
        }
        ImGui::SetNextItemWidth(110);
        ImGui::SliderInt("##k", &strip_steps, 2, 16, "%d steps");
        ImGui::SameLine();
        if (ImGui::Button("Decode strip", ImVec2(-1, 0))) request_strip();
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("K evenly spaced alphas decoded in one batch, laid out in a row");
        if (!interp_status.empty()) ImGui::TextDisabled("%s", interp_status.c_str());
    }

    void refit_pca() {
        std::vector<Latent> pts;
        for (const ReferencePoint& r : references) pts.push_back(r.mu);
        for (const Sample& s : samples.all())
            if (!s.latent.empty()) pts.push_back(s.latent);
        const LatentDistribution* ea = interp_cache.find_encoding(interp_a);
        const LatentDistribution* eb = interp_cache.find_encoding(interp_b);
        if (ea) pts.push_back(ea->mu);
        if (eb) pts.push_back(eb->mu);
        size_t dim = pts.empty() ? 0 : pts.front().size();
        pts.erase(std::remove_if(pts.begin(), pts.end(), [&](const Latent& p) { return p.size() != dim; }), pts.end());
        pca = fit_pca2(pts);
        pca_version = samples_version + 100000 * interp_cache.encodings();
    }

    void draw_latent_map() {
        if (!model_ready) {
            ImGui::TextDisabled("The latent map appears once a model is loaded.");
            return;
        }
        if (pca_version != samples_version + 100000 * interp_cache.encodings()) refit_pca();
        if (!pca.valid()) {
            ImGui::TextDisabled("Not enough latents to project yet.");
            return;
        }
        ImVec2 size = ImGui::GetContentRegionAvail();
        size.y = std::max(size.y - ImGui::GetTextLineHeightWithSpacing(), 60.0f);
        const ImVec2 o = ImGui::GetCursorScreenPos();
        ImGui::InvisibleButton("##map", size);
        const bool hovered = ImGui::IsItemHovered();
        ImDrawList* dl = ImGui::GetWindowDrawList();
        dl->AddRectFilled(o, ImVec2(o.x + size.x, o.y + size.y), IM_COL32(24, 25, 28, 255), 4);

        struct Pt {
            float x, y;
            ImU32 col;
            float r;
            std::string text;
            const Latent* z;
        };
        std::vector<Pt> pts;
        for (const ReferencePoint& r : references) {
            float x, y;
            project_pca2(pca, r.mu, &x, &y);
            pts.push_back({x, y, IM_COL32(150, 155, 165, 200), 3.0f, r.text, &r.mu});
        }
        for (const Sample& s : samples.all()) {
            if (s.latent.size() != pca.mean.size()) continue;
            float x, y;
            project_pca2(pca, s.latent, &x, &y);
            const std::string t = s.motion.label + "  " + (s.motion.provenance.text.empty() ? s.motion.provenance.source : s.motion.provenance.text);
            pts.push_back({x, y, ImGui::ColorConvertFloat4ToU32(to_imvec(s.colour)), 5.0f, t, &s.latent});
        }
        // Interpolation path between the two encoded ends (means), 24 segments.
        std::vector<ImVec2> path;
        const LatentDistribution* ea = interp_cache.find_encoding(interp_a);
        const LatentDistribution* eb = interp_cache.find_encoding(interp_b);
        float minx = 1e30f, maxx = -1e30f, miny = 1e30f, maxy = -1e30f;
        for (const Pt& p : pts) {
            minx = std::min(minx, p.x);
            maxx = std::max(maxx, p.x);
            miny = std::min(miny, p.y);
            maxy = std::max(maxy, p.y);
        }
        std::vector<std::pair<float, float>> path_xy;
        if (ea && eb && ea->mu.size() == pca.mean.size() && eb->mu.size() == pca.mean.size()) {
            for (int i = 0; i <= 24; ++i) {
                const float a = i / 24.0f;
                const Latent z = interpolate_latent(ea->mu, eb->mu, a, interp_method == InterpMethod::kSpherical);
                float x, y;
                project_pca2(pca, z, &x, &y);
                path_xy.push_back({x, y});
                minx = std::min(minx, x);
                maxx = std::max(maxx, x);
                miny = std::min(miny, y);
                maxy = std::max(maxy, y);
            }
        }
        const float pad = 14;
        const float sx = (size.x - 2 * pad) / std::max(maxx - minx, 1e-6f), sy = (size.y - 2 * pad) / std::max(maxy - miny, 1e-6f);
        const float s = std::min(sx, sy);  // same scale on both axes: distances stay honest
        const float cx = (minx + maxx) * 0.5f, cy = (miny + maxy) * 0.5f;
        auto to_screen = [&](float x, float y) { return ImVec2(o.x + size.x * 0.5f + (x - cx) * s, o.y + size.y * 0.5f - (y - cy) * s); };
        auto to_map = [&](ImVec2 p, float* x, float* y) {
            *x = cx + (p.x - o.x - size.x * 0.5f) / s;
            *y = cy - (p.y - o.y - size.y * 0.5f) / s;
        };
        for (const auto& [x, y] : path_xy) path.push_back(to_screen(x, y));
        if (path.size() > 1) {
            dl->AddPolyline(path.data(), static_cast<int>(path.size()), IM_COL32(110, 160, 235, 200), 0, 2.0f);
            dl->AddText(ImVec2(path.front().x + 4, path.front().y - 14), IM_COL32(110, 160, 235, 255), "A");
            dl->AddText(ImVec2(path.back().x + 4, path.back().y - 14), IM_COL32(110, 160, 235, 255), "B");
            const size_t k = static_cast<size_t>(std::lround(interp_alpha * 24));
            dl->AddCircle(path[std::min(k, path.size() - 1)], 6, IM_COL32(110, 160, 235, 255), 12, 2.0f);
        }
        int hovered_pt = -1;
        float best = 8.0f * 8.0f;
        const ImVec2 mouse = ImGui::GetIO().MousePos;
        for (int i = 0; i < static_cast<int>(pts.size()); ++i) {
            const ImVec2 p = to_screen(pts[i].x, pts[i].y);
            dl->AddCircleFilled(p, pts[i].r, pts[i].col, 12);
            const float d = (p.x - mouse.x) * (p.x - mouse.x) + (p.y - mouse.y) * (p.y - mouse.y);
            if (hovered && d < best) {
                best = d;
                hovered_pt = i;
            }
        }
        if (hovered) {
            if (hovered_pt >= 0) {
                const ImVec2 p = to_screen(pts[hovered_pt].x, pts[hovered_pt].y);
                dl->AddCircle(p, pts[hovered_pt].r + 3, IM_COL32(255, 255, 255, 230), 12, 1.5f);
                ImGui::SetTooltip("%s\nclick: decode this latent", pts[hovered_pt].text.c_str());
            } else {
                ImGui::SetTooltip("click: decode the latent at this point of the plane");
            }
            if (ImGui::IsMouseClicked(0)) {
                if (hovered_pt >= 0) {
                    request_decode_latent(*pts[hovered_pt].z, "map: " + pts[hovered_pt].text);
                } else {
                    float x, y;
                    to_map(mouse, &x, &y);
                    request_decode_latent(unproject_pca2(pca, x, y), format("map (%.2f, %.2f)", x, y));
                }
            }
        }
        const float explained = pca.total_variance > 0 ? 100.0f * (pca.variance[0] + pca.variance[1]) / pca.total_variance : 0;
        ImGui::TextDisabled("PCA of %d latents (%.0f%% of variance)", static_cast<int>(pts.size()), explained);
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("grey: %s\ncoloured: the samples on screen\nblue line: the interpolation path A-B",
                              model_is_glove ? "the training phrasings, one per action" : "typical KIT-ML sentences");
    }

    void draw_status_bar(const ImVec2& pos, const ImVec2& size) {
        ImGui::SetNextWindowPos(pos);
        ImGui::SetNextWindowSize(size);
        ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(10, 3));
        ImGui::Begin("##status", nullptr,
                     ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                         ImGuiWindowFlags_NoBringToFrontOnFocus);
        const WorkerStatus st = worker.status();
        // Scripts keep messages until replaced, so a screenshot does not depend on how fast it ran.
        const double now = scripted ? 0.0 : now_seconds();
        if (!error_message.empty() && now - error_time < 20.0) {
            ImGui::TextColored(kErrorColour, "%s", error_message.c_str());
            if (ImGui::IsItemClicked()) error_message.clear();
        } else if (st.busy) {
            ImGui::TextColored(kWarnColour, "%s%s", st.label.c_str(), st.queued ? format(" (+%d queued)", st.queued).c_str() : "");
        } else if (!info_message.empty() && now - info_time < 8.0) {
            ImGui::TextColored(kOkColour, "%s", info_message.c_str());
        } else {
            ImGui::TextDisabled("%d motion%s  |  %s", samples.size(), samples.size() == 1 ? "" : "s",
                                model_ready ? (model_kind + " model").c_str() : "no model");
        }
        if (show_timings() && last_enter_to_frame_ms >= 0) {
            const std::string t = format("Enter to frame: %.0f ms", last_enter_to_frame_ms);
            ImGui::SameLine(size.x - ImGui::CalcTextSize(t.c_str()).x - 12);
            ImGui::TextDisabled("%s", t.c_str());
        }
        ImGui::End();
        ImGui::PopStyleVar();
    }

    void draw_panels() {
        const ImGuiViewport* vp = ImGui::GetMainViewport();
        const ImVec2 wp = vp->WorkPos, ws = vp->WorkSize;
        const float status_h = ImGui::GetFrameHeight() + 2;
        const float left_w = std::clamp(ws.x * 0.24f, 290.0f, 420.0f);
        const float right_w = std::clamp(ws.x * 0.23f, 280.0f, 400.0f);
        const float timeline_h = ImGui::GetFrameHeightWithSpacing() + 16;
        const float body_h = ws.y - status_h;
        const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                       ImGuiWindowFlags_NoBringToFrontOnFocus;

        // Left: prompt above, sample list below.
        const float prompt_h = std::max(body_h * 0.62f, std::min(440.0f, body_h - 120));
        ImGui::SetNextWindowPos(wp);
        ImGui::SetNextWindowSize(ImVec2(left_w, prompt_h));
        ImGui::Begin("Prompt", nullptr, fixed);
        draw_prompt_panel();
        ImGui::End();
        ImGui::SetNextWindowPos(ImVec2(wp.x, wp.y + prompt_h));
        ImGui::SetNextWindowSize(ImVec2(left_w, body_h - prompt_h));
        ImGui::Begin("Samples", nullptr, fixed);
        draw_samples_panel();
        ImGui::End();

        // Centre: viewport and timeline.
        const float cx = wp.x + left_w, cw = ws.x - left_w - right_w;
        ImGui::SetNextWindowPos(ImVec2(cx, wp.y));
        ImGui::SetNextWindowSize(ImVec2(cw, body_h - timeline_h));
        ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(4, 4));
        ImGui::Begin("Viewport", nullptr, fixed | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
        draw_viewport();
        ImGui::End();
        ImGui::PopStyleVar();
        ImGui::SetNextWindowPos(ImVec2(cx, wp.y + body_h - timeline_h));
        ImGui::SetNextWindowSize(ImVec2(cw, timeline_h));
        ImGui::Begin("Timeline", nullptr, fixed | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
        draw_timeline();
        ImGui::End();

        // Right: interpolation above, latent map below.
        const float interp_h = std::min(250.0f, body_h * 0.45f);
        ImGui::SetNextWindowPos(ImVec2(wp.x + ws.x - right_w, wp.y));
        ImGui::SetNextWindowSize(ImVec2(right_w, interp_h));
        ImGui::Begin("Interpolation", nullptr, fixed);
        draw_interpolation_panel();
        ImGui::End();
        ImGui::SetNextWindowPos(ImVec2(wp.x + ws.x - right_w, wp.y + interp_h));
        ImGui::SetNextWindowSize(ImVec2(right_w, body_h - interp_h));
        ImGui::Begin("Latent map", nullptr, fixed | ImGuiWindowFlags_NoScrollbar);
        draw_latent_map();
        ImGui::End();

        draw_status_bar(ImVec2(wp.x, wp.y + body_h), ImVec2(ws.x, status_h));
    }

    // ----------------------------------------------------------------------------------------
    // [SECTION] Keyboard shortcuts
    // ----------------------------------------------------------------------------------------
    void handle_shortcuts() {
        ImGuiIO& io = ImGui::GetIO();
        if (dialog.is_open()) return;
        if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_O, false)) open_import_dialog();
        if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_E, false)) open_export_dialog();
        if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Q, false)) window->request_close();
        if (ImGui::IsKeyPressed(GLFW_KEY_F12, false)) open_snapshot_dialog();
        if (io.WantTextInput) return;  // typing in a text box: letters are text, not commands
        if (key_pressed(ImGuiKey_Space, false)) timeline.toggle_play();
        const int big = io.KeyShift ? 10 : 1;
        if (key_pressed(ImGuiKey_LeftArrow)) timeline.step(-big);
        if (key_pressed(ImGuiKey_RightArrow)) timeline.step(big);
        if (key_pressed(ImGuiKey_Home, false)) timeline.set_frame(0);
        if (key_pressed(ImGuiKey_End, false)) timeline.set_frame(timeline.frames() - 1);
        if (io.KeyCtrl) return;
        if (ImGui::IsKeyPressed(GLFW_KEY_EQUAL) || ImGui::IsKeyPressed(GLFW_KEY_KP_ADD)) timeline.speed_up();
        if (ImGui::IsKeyPressed(GLFW_KEY_MINUS) || ImGui::IsKeyPressed(GLFW_KEY_KP_SUBTRACT)) timeline.speed_down();
        if (ImGui::IsKeyPressed(GLFW_KEY_L, false)) timeline.set_loop(!timeline.loop());
        if (ImGui::IsKeyPressed(GLFW_KEY_R, false))
            scene_options.layout = scene_options.layout == SceneLayout::kRow ? SceneLayout::kOverlay : SceneLayout::kRow;
        if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) set_follow(camera.mode != CameraMode::kFollow);
        if (ImGui::IsKeyPressed(GLFW_KEY_C, false)) scene_options.foot_contact = !scene_options.foot_contact;
        if (ImGui::IsKeyPressed(GLFW_KEY_T, false)) scene_options.trajectory = !scene_options.trajectory;
        if (ImGui::IsKeyPressed(GLFW_KEY_1, false)) set_preset(CameraMode::kAuto);
        if (ImGui::IsKeyPressed(GLFW_KEY_2, false)) set_preset(CameraMode::kFront);
        if (ImGui::IsKeyPressed(GLFW_KEY_3, false)) set_preset(CameraMode::kSide);
        if (ImGui::IsKeyPressed(GLFW_KEY_4, false)) set_preset(CameraMode::kTop);
        if (ImGui::IsKeyPressed(GLFW_KEY_G, false) && !prompt.empty()) {
            roll_seed();
            request_generate();
        }
    }

    // ----------------------------------------------------------------------------------------
    // [SECTION] Script runner (--gui-script) and benchmark figures
    // ----------------------------------------------------------------------------------------
    void script_fail(const GuiScriptCommand& c, const std::string& why) {
        std::fprintf(stderr, "temos-viz: %s:%d: %s\n", params.gui_script.c_str(), c.line, why.c_str());
        script_failed = true;
    }

    void sweep_step() {
        if (sweep_remaining <= 0) return;
        --sweep_remaining;
        if (sweep_remaining == 0) {
            figures.sweep_seconds = now_seconds() - sweep_started;
            figures.sweep_updates = sweep_total;
            return;
        }
        // Positions never decoded before (odd thousandths), so each one reaches the decoder.
        interp_alpha = std::fmod(0.0005f + 0.617f * static_cast<float>(sweep_total - sweep_remaining), 1.0f);
        request_interp_alpha();
    }

    // Runs commands until one needs frames to pass. Called at the start of each frame.
    void script_tick() {
        if (script_wait_frames > 0) {
            --script_wait_frames;
            return;
        }
        if (script_wait_idle) {
            const bool idle = worker.idle() && requested_alpha < 0 && sweep_remaining == 0;
            if (!idle) {
                if (now_seconds() > script_deadline) {
                    script_fail(script[script_pc - 1], "timed out waiting for the worker");
                    window->request_close();
                }
                return;
            }
            script_wait_idle = false;
            script_wait_frames = 2;  // let the panels show the results before the next command
            return;
        }
        if (!pending_screenshot.empty()) return;
        while (script_pc < script.size()) {
            const GuiScriptCommand& c = script[script_pc++];
            const double n = c.arg.empty() ? 0 : script_number(c);
            if (c.name == "size") {
                std::istringstream a(c.arg);
                int w = 0, h = 0;
                a >> w >> h;
                window->set_size(w, h);
                script_wait_frames = 3;
                return;
            } else if (c.name == "prompt") {
                prompt = c.arg;
            } else if (c.name == "samples") {
                num_samples = std::clamp(static_cast<int>(n), 1, 16);
            } else if (c.name == "seed") {
                seed = static_cast<long long>(n);
            } else if (c.name == "fact") {
                fact = static_cast<float>(n);
            } else if (c.name == "duration") {
                duration_seconds = n;
            } else if (c.name == "mean") {
                mean_latent = c.arg == "on";
            } else if (c.name == "generate") {
                request_generate();
            } else if (c.name == "wait") {
                script_wait_idle = true;
                script_deadline = now_seconds() + (c.arg.empty() ? 60.0 : n);
                return;
            } else if (c.name == "frames") {
                script_wait_frames = static_cast<int>(n);
                return;
            } else if (c.name == "frame") {
                timeline.set_frame(static_cast<int>(n));
            } else if (c.name == "play") {
                timeline.play();
            } else if (c.name == "pause") {
                timeline.pause();
            } else if (c.name == "interp_a") {
                interp_a = {false, c.arg};
            } else if (c.name == "interp_a_file") {
                interp_a = {true, c.arg};
            } else if (c.name == "import") {
                request_import(c.arg);
            } else if (c.name == "export") {
                request_export(c.arg);
            } else if (c.name == "snapshot") {
                snapshot(c.arg);
            } else if (c.name == "interp_b") {
                interp_b = {false, c.arg};
            } else if (c.name == "interp_alpha") {
                interp_alpha = static_cast<float>(std::clamp(n, 0.0, 1.0));
                request_interp_alpha();
            } else if (c.name == "interp_strip") {
                strip_steps = std::clamp(static_cast<int>(n), 2, 16);
                request_strip();
            } else if (c.name == "interp_sweep") {
                sweep_total = sweep_remaining = std::max(1, static_cast<int>(n)) + 1;
                sweep_started = now_seconds();
                sweep_step();
                script_wait_idle = true;
                script_deadline = now_seconds() + 120.0;
                return;
            } else if (c.name == "layout") {
                scene_options.layout = c.arg == "row" ? SceneLayout::kRow : SceneLayout::kOverlay;
            } else if (c.name == "camera") {
                if (c.arg == "follow") set_follow(true);
                else set_preset(c.arg == "front" ? CameraMode::kFront : c.arg == "side" ? CameraMode::kSide
                                : c.arg == "top" ? CameraMode::kTop : CameraMode::kAuto);
            } else if (c.name == "dialog") {
                if (c.arg == "import") open_import_dialog();
                else if (c.arg == "export") open_export_dialog();
                else if (c.arg == "snapshot") open_snapshot_dialog();
                else open_model_dialog();
            } else if (c.name == "expect_samples") {
                const int shown = static_cast<int>(samples.visible_indices().size());
                if (shown != static_cast<int>(n)) script_fail(c, format("expected %d samples on screen, found %d", static_cast<int>(n), shown));
            } else if (c.name == "screenshot") {
                pending_screenshot = c.arg;
                return;
            } else if (c.name == "quit") {
                script_pc = script.size();
            }
        }
        window->request_close();
    }

    void take_pending_screenshot() {
        if (pending_screenshot.empty()) return;
        int w = 0, h = 0;
        window->framebuffer_size(&w, &h);
        try {
            write_png(pending_screenshot, read_window_pixels(w, h));
            std::printf("screenshot: %s (%dx%d)\n", pending_screenshot.c_str(), w, h);
            // The 3D picture's rectangle, so a test can tell the panels from the renderer's pixels.
            std::printf("gui-script: viewport: %d %d %d %d\n", static_cast<int>(viewport_origin.x),
                        static_cast<int>(viewport_origin.y), static_cast<int>(viewport_size.x), static_cast<int>(viewport_size.y));
        } catch (const std::exception& e) {
            std::fprintf(stderr, "temos-viz: screenshot %s: %s\n", pending_screenshot.c_str(), e.what());
            script_failed = true;
        }
        pending_screenshot.clear();
    }

    void print_bench() {
        int w = 0, h = 0;
        window->framebuffer_size(&w, &h);
        std::printf("GUI benchmark (%dx%d, %s)\n", w, h, gl_renderer.c_str());
        auto line = [](const char* what, const std::vector<double>& v) {
            if (v.empty()) std::printf("  %-34s no frames measured\n", what);
            else
                std::printf("  %-34s mean %6.2f ms  p95 %6.2f ms  max %6.2f ms  (%zu frames, %.0f fps)\n", what, mean_of(v),
                            percentile(v, 0.95), percentile(v, 1.0), v.size(), 1000.0 / std::max(mean_of(v), 1e-6));
        };
        line("frame time, idle:", figures.idle_ms);
        line("frame time, while generating:", figures.busy_ms);
        line("  3D pass (when the picture changed):", figures.viewport_ms);
        line("  frames reusing the 3D picture:", figures.reuse_ms);
        if (!figures.enter_to_frame_ms.empty())
            std::printf("  %-34s median %6.1f ms  max %6.1f ms  (%zu generations)\n", "Enter to first frame:",
                        percentile(figures.enter_to_frame_ms, 0.5), percentile(figures.enter_to_frame_ms, 1.0),
                        figures.enter_to_frame_ms.size());
        if (figures.sweep_updates > 0)
            std::printf("  %-34s %6.1f updates/s (%d new positions, each decoded)\n", "interpolation slider:",
                        figures.sweep_updates / std::max(figures.sweep_seconds, 1e-9), figures.sweep_updates);
        std::fflush(stdout);
    }

    // ----------------------------------------------------------------------------------------
    // [SECTION] Main loop
    // ----------------------------------------------------------------------------------------
    void frame() {
        const double t0 = now_seconds();
        drew_3d = false;
        const double dt = std::min(t0 - last_frame_time, 0.25);  // a stall must not jump the clock far
        last_frame_time = t0;
        apply_completions();
        if (scripted) script_tick();
        if (timeline.frames() != samples.max_visible_frames()) timeline.set_length(samples.max_visible_frames(), kTemosFps);
        timeline.advance(dt);

        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        handle_shortcuts();
        draw_menu_bar();
        draw_panels();
        handle_dialog();
        ImGui::Render();

        int fw = 0, fh = 0;
        window->framebuffer_size(&fw, &fh);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glViewport(0, 0, fw, fh);
        glClearColor(0.10f, 0.105f, 0.115f, 1);
        glClear(GL_COLOR_BUFFER_BIT);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        take_pending_screenshot();
        window->swap_buffers();
        if (bench) glFinish();  // measured frame time includes the GPU's work (llvmpipe renders on the CPU)

        const double t1 = now_seconds();
        frame_ms = 0.9 * frame_ms + 0.1 * (t1 - t0) * 1000.0;
        const WorkerStatus st = worker.status();
        if (bench && !samples.empty()) {
            if (st.busy && st.lane == "generate") figures.busy_ms.push_back((t1 - t0) * 1000.0);
            else if (!st.busy && !awaiting_first_frame) figures.idle_ms.push_back((t1 - t0) * 1000.0);
            if (!drew_3d) figures.reuse_ms.push_back((t1 - t0) * 1000.0);
        }
        if (awaiting_first_frame) {
            awaiting_first_frame = false;
            last_enter_to_frame_ms = (t1 - generate_submitted_at) * 1000.0;
            figures.enter_to_frame_ms.push_back(last_enter_to_frame_ms);
        }
    }

    int run() {
        std::signal(SIGINT, on_stop_signal);
        std::signal(SIGTERM, on_stop_signal);
        while (!window->should_close()) {
            if (g_stop_requested) {
                window->request_close();
                break;
            }
            // An idle window sleeps until input (or 100 ms, to pick up worker results); playback,
            // a busy worker and scripts redraw continuously.
            const bool animate = scripted || timeline.playing() || !worker.idle() || awaiting_first_frame;
            window->wait_events(animate ? 0.0 : 0.1);
            frame();
        }
        if (scripted) std::printf("gui-script: samples on screen: %d\n", static_cast<int>(samples.visible_indices().size()));
        if (bench) print_bench();
        shutdown();
        return script_failed ? 1 : 0;
    }
};

GuiApp::GuiApp(const GuiStart& start) : impl_(std::make_unique<Impl>(start)) { impl_->init(); }

GuiApp::~GuiApp() = default;

int GuiApp::run() { return impl_->run(); }

}  // namespace tv
