// script_runner.cpp: see script_runner.h.
#include "app/gui/script_runner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "app/gui/panels.h"
#include "motion/format.h"

namespace tv {
namespace {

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

CameraMode camera_mode(const std::string& name) {
    if (name == "front") return CameraMode::kFront;
    if (name == "side") return CameraMode::kSide;
    if (name == "top") return CameraMode::kTop;
    return CameraMode::kAuto;
}

}  // namespace

ScriptRunner::ScriptRunner(GuiState& state, std::vector<GuiScriptCommand> script, std::string path)
    : s_(state), script_(std::move(script)), path_(std::move(path)) {}

void ScriptRunner::fail(const GuiScriptCommand& c, const std::string& why) {
    std::fprintf(stderr, "temos-viz: %s:%d: %s\n", path_.c_str(), c.line, why.c_str());
    failed_ = true;
}

void ScriptRunner::sweep_step() {
    SliderSweep& w = s_.sweep;
    if (w.remaining <= 0) return;
    --w.remaining;
    if (w.remaining == 0) {
        s_.figures.sweep_seconds = now_seconds() - w.started;
        s_.figures.sweep_updates = w.total;
        return;
    }
    // Positions never decoded before (odd thousandths), so each one reaches the decoder.
    s_.interp.alpha = std::fmod(0.0005f + 0.617f * static_cast<float>(w.total - w.remaining), 1.0f);
    interpolate_at_alpha(s_);
}

void ScriptRunner::on_event(const SessionEvent& e) {
    if (s_.sweep.remaining <= 0) return;
    if (e.kind == SessionEvent::Kind::kInterpolated) sweep_step();
    // A failed step ends the sweep (the failure itself fails the script), instead of a timeout.
    if (e.kind == SessionEvent::Kind::kFailed && e.lane == Lane::kInterpolation) s_.sweep.remaining = 0;
}

void ScriptRunner::tick() {
    if (wait_frames_ > 0) {
        --wait_frames_;
        return;
    }
    if (wait_idle_) {
        const bool idle = s_.session.idle() && s_.interp.requested_alpha < 0 && s_.sweep.remaining == 0;
        if (!idle) {
            if (now_seconds() > deadline_) {
                fail(script_[pc_ - 1], "timed out waiting for the worker");
                s_.window->request_close();
            }
            return;
        }
        wait_idle_ = false;
        wait_frames_ = 2;  // let the panels show the results before the next command
        return;
    }
    if (!pending_screenshot_.empty()) return;
    stop_ = false;
    while (pc_ < script_.size() && !stop_) run_command(script_[pc_++]);
    if (!stop_) s_.window->request_close();
}

void ScriptRunner::run_command(const GuiScriptCommand& c) {
    const double n = c.arg.empty() ? 0 : script_number(c);
    switch (c.op) {
    case ScriptOp::kSize: {
        std::istringstream a(c.arg);
        int w = 0, h = 0;
        a >> w >> h;
        s_.window->set_size(w, h);
        wait_frames_ = 3;
        stop_ = true;
        break;
    }
    case ScriptOp::kPrompt: s_.prompt.text = c.arg; break;
    case ScriptOp::kSamples: s_.prompt.samples = std::clamp(static_cast<int>(n), 1, 16); break;
    case ScriptOp::kSeed: s_.prompt.seed = static_cast<long long>(n); break;
    case ScriptOp::kFact: s_.prompt.fact = static_cast<float>(n); break;
    case ScriptOp::kDuration: s_.prompt.duration_seconds = n; break;
    case ScriptOp::kMean: s_.prompt.mean = c.arg == "on"; break;
    case ScriptOp::kGenerate: generate_from_prompt(s_); break;
    case ScriptOp::kWait:
        wait_idle_ = true;
        deadline_ = now_seconds() + (c.arg.empty() ? 60.0 : n);
        stop_ = true;
        break;
    case ScriptOp::kFrames:
        wait_frames_ = static_cast<int>(n);
        stop_ = true;
        break;
    case ScriptOp::kFrame: s_.session.timeline().set_frame(static_cast<int>(n)); break;
    case ScriptOp::kPlay: s_.session.timeline().play(); break;
    case ScriptOp::kPause: s_.session.timeline().pause(); break;
    case ScriptOp::kInterpA: s_.interp.a = {false, c.arg}; break;
    case ScriptOp::kInterpAFile: s_.interp.a = {true, c.arg}; break;
    case ScriptOp::kInterpB: s_.interp.b = {false, c.arg}; break;
    case ScriptOp::kInterpAlpha:
        s_.interp.alpha = static_cast<float>(std::clamp(n, 0.0, 1.0));
        interpolate_at_alpha(s_);
        break;
    case ScriptOp::kInterpStrip:
        s_.interp.strip_steps = std::clamp(static_cast<int>(n), 2, 16);
        interpolate_strip(s_);
        break;
    case ScriptOp::kInterpSweep:
        s_.sweep.total = s_.sweep.remaining = std::max(1, static_cast<int>(n)) + 1;
        s_.sweep.started = now_seconds();
        sweep_step();
        wait_idle_ = true;
        deadline_ = now_seconds() + 120.0;
        stop_ = true;
        break;
    case ScriptOp::kImport: s_.session.import_motion(c.arg); break;
    case ScriptOp::kExport: export_selected(s_, c.arg); break;
    case ScriptOp::kSnapshot: save_snapshot(s_, c.arg); break;
    case ScriptOp::kLayout: s_.view.options.layout = c.arg == "row" ? SceneLayout::kRow : SceneLayout::kOverlay; break;
    case ScriptOp::kCamera:
        if (c.arg == "follow") set_follow(s_, true);
        else set_camera_preset(s_, camera_mode(c.arg));
        break;
    case ScriptOp::kDialog:
        if (c.arg == "import") open_import_dialog(s_);
        else if (c.arg == "export") open_export_dialog(s_);
        else if (c.arg == "snapshot") open_snapshot_dialog(s_);
        else open_model_dialog(s_);
        break;
    case ScriptOp::kExpectSamples: {
        const int shown = static_cast<int>(s_.session.samples().visible_indices().size());
        if (shown != static_cast<int>(n)) fail(c, format("expected %d samples on screen, found %d", static_cast<int>(n), shown));
        break;
    }
    case ScriptOp::kScreenshot:
        pending_screenshot_ = c.arg;
        stop_ = true;
        break;
    case ScriptOp::kQuit: pc_ = script_.size(); break;
    }
}

void ScriptRunner::take_pending_screenshot() {
    if (pending_screenshot_.empty()) return;
    int w = 0, h = 0;
    s_.window->framebuffer_size(&w, &h);
    try {
        write_png(pending_screenshot_, read_window_pixels(w, h));
        std::printf("screenshot: %s (%dx%d)\n", pending_screenshot_.c_str(), w, h);
        // The 3D picture's rectangle, so a test can tell the panels from the renderer's pixels.
        std::printf("gui-script: viewport: %d %d %d %d\n", static_cast<int>(s_.view.origin.x), static_cast<int>(s_.view.origin.y),
                    static_cast<int>(s_.view.size.x), static_cast<int>(s_.view.size.y));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "temos-viz: screenshot %s: %s\n", pending_screenshot_.c_str(), e.what());
        failed_ = true;
    }
    pending_screenshot_.clear();
}

void ScriptRunner::print_bench() const {
    int w = 0, h = 0;
    s_.window->framebuffer_size(&w, &h);
    const BenchFigures& f = s_.figures;
    std::printf("GUI benchmark (%dx%d, %s)\n", w, h, s_.gl_renderer.c_str());
    auto line = [](const char* what, const std::vector<double>& v) {
        if (v.empty()) std::printf("  %-34s no frames measured\n", what);
        else
            std::printf("  %-34s mean %6.2f ms  p95 %6.2f ms  max %6.2f ms  (%zu frames, %.0f fps)\n", what, mean_of(v),
                        percentile(v, 0.95), percentile(v, 1.0), v.size(), 1000.0 / std::max(mean_of(v), 1e-6));
    };
    line("frame time, idle:", f.idle_ms);
    line("frame time, while generating:", f.busy_ms);
    line("  3D pass (when the picture changed):", f.viewport_ms);
    line("  frames reusing the 3D picture:", f.reuse_ms);
    if (!f.enter_to_frame_ms.empty())
        std::printf("  %-34s median %6.1f ms  max %6.1f ms  (%zu generations)\n", "Enter to first frame:",
                    percentile(f.enter_to_frame_ms, 0.5), percentile(f.enter_to_frame_ms, 1.0), f.enter_to_frame_ms.size());
    if (f.sweep_updates > 0)
        std::printf("  %-34s %6.1f updates/s (%d new positions, each decoded)\n", "interpolation slider:",
                    f.sweep_updates / std::max(f.sweep_seconds, 1e-9), f.sweep_updates);
    std::fflush(stdout);
}

}  // namespace tv
