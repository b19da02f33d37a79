// render_cli.cpp: --render FILE.png, --frames DIR, --video FILE.mp4 and --bench-render: headless
// images of motions through the one SceneRenderer (renderer/), on an OSMesa context, so they work
// with no X server and no DISPLAY.
//
// Every user mistake is caught before rendering (check_render_request: paths, camera, layout,
// sizes; render_motions: frame/time range) and no partial image is ever left behind: PNGs go
// through tv::write_file_atomically, the video through a temporary of the command's output transaction.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "app/commands.h"
#include "motion/error.h"
#include "motion/format.h"
#include "motion/file_io.h"
#include "motion/npy.h"
#include "motion/output_transaction.h"
#include "renderer/headless_renderer.h"
#include "renderer/scene.h"
#include "renderer/synthetic_motion.h"

namespace tv {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

namespace {

// Memory one image needs: the FBO (colour + depth, 8 bytes per supersampled pixel), the RGBA
// read-back and its RGB copy (7 more), then the downsampled image and its PNG (~6 per pixel).
double image_bytes(int width, int height) {
    const double k = default_supersample(width, height);
    return static_cast<double>(width) * height * (k * k * 15.0 + 6.0);
}

double physical_memory_bytes() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
    return pages > 0 && page > 0 ? static_cast<double>(pages) * page : 0.0;
}

bool ffmpeg_available() {
    return std::system("command -v ffmpeg >/dev/null 2>&1") == 0;
}

bool is_directory(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::string frame_file(const std::string& dir, int frame) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05d.png", frame);
    return (std::filesystem::path(dir) / name).string();
}

// The motion that defines the timeline: the longest visible one (frames are counted on it).
int reference_motion(const Scene& scene) {
    int best = 0;
    for (size_t i = 0; i < scene.motions.size(); ++i)
        if (scene.motions[i].duration_seconds() > scene.motions[best].duration_seconds()) best = static_cast<int>(i);
    return best;
}

Scene build_scene(const std::vector<Motion>& motions, const CliParams& params) {
    Scene scene;
    for (const Motion& m : motions) {
        scene.motions.push_back(prepare_scene_motion(m));
        SceneMotion& s = scene.motions.back();
        // A generated motion is named by its prompt, files by their stem. Samples that share a
        // prompt keep their own short label ("#1", "#2", ...): several copies of one long
        // sentence above neighbouring bodies would only overprint each other.
        const auto same_text = [&](const Motion& o) { return o.provenance.text == m.provenance.text; };
        const bool shared = std::count_if(motions.begin(), motions.end(), same_text) > 1;
        if (!m.provenance.text.empty() && !shared) s.label = m.provenance.text;
    }
    std::vector<std::string> labels;
    for (const SceneMotion& s : scene.motions) labels.push_back(s.label);
    drop_shared_prefix(labels);
    for (size_t i = 0; i < labels.size(); ++i) scene.motions[i].label = labels[i];
    assign_default_tints(scene);
    // One file needs no name tag; several (or generated motions) do.
    const bool generated = !motions.empty() && !motions.front().provenance.text.empty();
    scene.options.labels = motions.size() > 1 || generated;
    scene.options.layout = parse_scene_layout(params.layout);
    scene.options.sequence = params.sequence;
    return scene;
}

void log_verbose(const CliParams& params, const std::string& line) {
    if (params.verbose) std::fprintf(stderr, "temos-viz: %s\n", line.c_str());
}

// 'text' for sh, with embedded single quotes escaped.
std::string shell_quote(const std::string& text) {
    std::string out = "'";
    for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

void write_video(HeadlessRenderer& renderer, Scene& scene, const Camera& camera, const CliParams& params,
                 const SceneMotion& ref, int supersample) {
    // ffmpeg writes a temporary of the command's output transaction: renamed with the other outputs,
    // removed on failure.
    const std::string temp = output_temporary_for(params.video_path);
    char command[4096];
    // yuv420p needs even sizes: pad by one pixel when odd.
    std::snprintf(command, sizeof(command),
                  "ffmpeg -y -loglevel error -f rawvideo -pix_fmt rgb24 -s %dx%d -framerate %.6g -i - "
                  "-vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p -movflags +faststart %s",
                  params.width, params.height, static_cast<double>(ref.fps), shell_quote(temp).c_str());
    FILE* pipe = ::popen(command, "w");
    if (!pipe) throw std::runtime_error("--video: could not start ffmpeg");
    bool ok = true;
    for (int f = 0; f < ref.frames() && ok; ++f) {
        scene.time = f / static_cast<double>(ref.fps);
        const Image image = renderer.render(scene, camera, params.width, params.height, supersample);
        ok = std::fwrite(image.rgb.data(), 1, image.rgb.size(), pipe) == image.rgb.size();
    }
    const int status = ::pclose(pipe);
    if (!ok || status != 0) throw std::runtime_error("--video: ffmpeg failed (exit status " + std::to_string(status) + ")");
}

// --frame / --time as a time on the scene's timeline, checked against the reference motion
// before any GL work so a bad frame writes nothing; default: the middle frame.
double still_time(const SceneMotion& ref, const CliParams& params) {
    int frame = (ref.frames() - 1) / 2;
    if (params.frame >= 0) {
        if (params.frame >= ref.frames())
            throw InputError("--frame " + std::to_string(params.frame) + ": out of range, the motion has " +
                             std::to_string(ref.frames()) + " frames (0.." + std::to_string(ref.frames() - 1) + ")");
        frame = params.frame;
    }
    if (params.time >= 0) {
        if (params.time > ref.duration_seconds() + 1e-9)
            throw InputError("--time " + std::to_string(params.time) + ": out of range, the motion lasts " +
                             std::to_string(ref.duration_seconds()) + " s");
        return params.time;
    }
    return frame / static_cast<double>(ref.fps);
}

}  // namespace

void check_render_request(const CliParams& params) {
    // cli.cpp bounds each side (16..8192); refuse sizes this machine cannot hold before any work.
    const double need = image_bytes(params.width, params.height), have = physical_memory_bytes();
    if (have > 0.0 && need > 0.5 * have)
        throw InputError("--size: " + std::to_string(params.width) + "x" + std::to_string(params.height) + " needs about " +
                         std::to_string(static_cast<long long>(need / 1048576.0)) + " MB, more than half of this machine's " +
                         std::to_string(static_cast<long long>(have / 1048576.0)) + " MB");
    parse_camera_spec(params.camera);
    parse_scene_layout(params.layout);
    if (params.sequence > 0 && params.render_path.empty())
        throw InputError("--sequence: a sequence still needs --render FILE.png");
    if (!params.render_path.empty()) {
        if (file_extension(params.render_path) != ".png")
            throw InputError("--render: expected a .png file, got '" + params.render_path + "'");
        check_output_path(params.render_path);
    }
    if (!params.frames_dir.empty()) {
        if (std::filesystem::exists(params.frames_dir) && !is_directory(params.frames_dir))
            throw InputError("--frames: '" + params.frames_dir + "' exists and is not a directory");
        if (!is_directory(params.frames_dir)) {
            const std::filesystem::path parent = std::filesystem::absolute(params.frames_dir).parent_path();
            if (!is_directory(parent.string()))
                throw InputError("--frames: the parent directory of '" + params.frames_dir + "' does not exist");
            if (::access(parent.c_str(), W_OK) != 0)
                throw InputError("--frames: cannot create '" + params.frames_dir + "' (parent not writable)");
        } else if (::access(params.frames_dir.c_str(), W_OK) != 0) {
            throw InputError("--frames: directory '" + params.frames_dir + "' is not writable");
        } else if (!std::filesystem::is_empty(params.frames_dir) && !params.overwrite) {
            // An earlier, longer sequence would leave its stale frames beside the new ones.
            throw InputError("--frames: directory '" + params.frames_dir +
                             "' is not empty (choose an empty one, or pass --overwrite to write into it)");
        }
    }
    if (!params.video_path.empty()) {
        check_output_path(params.video_path);
        if (!ffmpeg_available())
            throw InputError("--video: ffmpeg is not installed (not found on PATH); install it (apt-get install ffmpeg) or use --frames DIR for numbered PNGs");
    }
}

Scene still_scene(const std::vector<Motion>& motions, const CliParams& params) {
    if (motions.empty()) throw InputError("--render: no motion to render");
    Scene scene = build_scene(motions, params);
    scene.time = still_time(scene.motions[reference_motion(scene)], params);
    return scene;
}

Image render_still(HeadlessRenderer& renderer, const Scene& scene, const CliParams& params) {
    return renderer.render(scene, parse_camera_spec(params.camera), params.width, params.height,
                           default_supersample(params.width, params.height));
}

void render_motions(const std::vector<Motion>& motions, const CliParams& params) {
    const auto t0 = std::chrono::steady_clock::now();
    Scene scene = still_scene(motions, params);
    const Camera camera = parse_camera_spec(params.camera);
    const SceneMotion& ref = scene.motions[reference_motion(scene)];

    const double t_scene = seconds_since(t0);
    HeadlessRenderer renderer;
    const double t_context = seconds_since(t0);
    const int supersample = default_supersample(params.width, params.height);
    log_verbose(params, "GL renderer: " + renderer.renderer_string() + " (backend osmesa)");
    log_verbose(params, "camera " + params.camera + ", layout " + params.layout + ", " + std::to_string(params.width) +
                            "x" + std::to_string(params.height) + ", supersampling " + std::to_string(supersample) + "x");

    if (!params.render_path.empty()) {
        write_png(params.render_path, render_still(renderer, scene, params));
        log_verbose(params, "wrote " + params.render_path + " (frame " + std::to_string(ref.frame_at(scene.time)) + ")");
    }
    if (!params.frames_dir.empty()) {
        create_output_directories(params.frames_dir);
        for (int f = 0; f < ref.frames(); ++f) {
            scene.time = f / static_cast<double>(ref.fps);
            write_png(frame_file(params.frames_dir, f), renderer.render(scene, camera, params.width, params.height, supersample));
        }
        log_verbose(params, "wrote " + std::to_string(ref.frames()) + " frames to " + params.frames_dir);
    }
    if (!params.video_path.empty()) {
        write_video(renderer, scene, camera, params, ref, supersample);
        log_verbose(params, "wrote " + params.video_path);
    }
    log_verbose(params, "timings: scene " + std::to_string(t_scene) + " s, GL context + shaders " +
                            std::to_string(t_context - t_scene) + " s, images " + std::to_string(seconds_since(t0) - t_context) + " s");
}

}  // namespace tv

// --bench-render ----------------------------------------------------------------------------------

namespace tv {
namespace {

Scene bench_scene(int skeletons) {
    Scene scene;
    for (int i = 0; i < skeletons; ++i) {
        SyntheticWalkParams p;
        p.frames = 120;
        p.phase = 0.9f * i;
        p.turn_rate = 0.15f * (i - skeletons / 2);
        p.speed = 800.0f + 60.0f * i;
        Motion m = make_synthetic_walk(p);
        m.label = "walker " + std::to_string(i + 1);
        scene.motions.push_back(prepare_scene_motion(m));
    }
    assign_default_tints(scene);
    scene.options.layout = skeletons > 1 ? SceneLayout::kRow : SceneLayout::kOverlay;
    scene.options.labels = skeletons > 1;
    return scene;
}

double process_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

struct FpsResult {
    double fps = 0.0;           // wall clock, whole run
    double best_fps = 0.0;      // best window of 10 frames (least disturbed by other processes)
    double cpu_ms = 0.0;        // process CPU time per frame, all llvmpipe threads together
};

// Frames per second of the window's path (draw into a bound framebuffer, wait for the GPU), and
// the CPU time per frame, which does not depend on what else the machine is running.
FpsResult measure_fps(HeadlessRenderer& renderer, Scene& scene, const Camera& camera, int width, int height,
                      bool read_back, int supersample) {
    const double duration = scene_duration(scene);
    auto frame = [&](int i) {
        scene.time = std::fmod(i / 12.5, duration);
        if (read_back) renderer.render(scene, camera, width, height, supersample);
        else renderer.render_only(scene, camera, width, height);
    };
    for (int i = 0; i < 5; ++i) frame(i);  // warm-up: shader JIT, buffer growth
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = process_cpu_seconds();
    int n = 0;
    FpsResult r;
    auto window_start = std::chrono::steady_clock::now();
    while (n < 30 || (seconds_since(t0) < 2.0 && n < 2000)) {
        frame(n++);
        if (n % 10 == 0) {
            r.best_fps = std::max(r.best_fps, 10.0 / seconds_since(window_start));
            window_start = std::chrono::steady_clock::now();
        }
    }
    r.fps = n / seconds_since(t0);
    r.cpu_ms = 1000.0 * (process_cpu_seconds() - cpu0) / n;
    return r;
}

std::string self_executable() {
    // When the binary was rebuilt while running, the link reads "... (deleted)": the path still
    // names the new binary.
    std::string path = std::filesystem::read_symlink("/proc/self/exe").string();
    const std::string deleted = " (deleted)";
    if (path.size() > deleted.size() && path.compare(path.size() - deleted.size(), deleted.size(), deleted) == 0)
        path.resize(path.size() - deleted.size());
    return path;
}

}  // namespace

int run_bench_render(const CliParams& params) {
    const int width = 960, height = 540;
    HeadlessRenderer renderer;
    std::printf("render benchmark (offscreen OSMesa)\n  GL renderer: %s\n  hardware threads: %u\n",
                renderer.renderer_string().c_str(), std::max(1u, std::thread::hardware_concurrency()));
    const Camera camera = parse_camera_spec(params.camera);
    for (int skeletons : {1, 5}) {
        Scene scene = bench_scene(skeletons);
        const FpsResult drawn = measure_fps(renderer, scene, camera, width, height, false, 1);
        const FpsResult read = measure_fps(renderer, scene, camera, width, height, true, default_supersample(width, height));
        std::printf("  %d skeleton%s at %dx%d: window path (draw) %6.1f fps (best 10 frames %6.1f), %5.1f CPU ms/frame\n",
                    skeletons, skeletons > 1 ? "s" : " ", width, height, drawn.fps, drawn.best_fps, drawn.cpu_ms);
        std::printf("                          snapshot path (%dx supersampled, read back) %5.1f fps (best %5.1f), %5.1f CPU ms/frame\n",
                    default_supersample(width, height), read.fps, read.best_fps, read.cpu_ms);
    }

    // One snapshot process, start to PNG: the binary itself on a synthetic NPY motion.
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("temos-viz-bench-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    SyntheticWalkParams p;
    p.fps = kKitFps;  // [T,21,3] .npy files are read as the official 100-fps sampling output
    p.frames = 321;
    write_npy_file((dir / "walk.npy").string(), motion_to_npy(make_synthetic_walk(p)), NpyDtype::kFloat32);
    const std::string command = shell_quote(self_executable()) + " --headless --motion " + shell_quote((dir / "walk.npy").string()) +
                                " --render " + shell_quote((dir / "walk.png").string()) + " >/dev/null 2>&1";
    std::vector<double> times;
    for (int run = 0; run < 5; ++run) {
        const auto t0 = std::chrono::steady_clock::now();
        const int rc = std::system(command.c_str());
        times.push_back(seconds_since(t0));
        if (rc != 0) {
            std::filesystem::remove_all(dir);
            throw std::runtime_error("--bench-render: the snapshot process failed: " + command);
        }
    }
    std::filesystem::remove_all(dir);
    std::sort(times.begin(), times.end());
    std::printf("  snapshot process (--headless --motion walk.npy --render walk.png, %dx%d): median %.3f s, min %.3f s over %zu runs\n",
                width, height, times[times.size() / 2], times.front(), times.size());
    // The process start alone (the same binary printing --help): what the snapshot cannot go below.
    std::vector<double> start;
    for (int run = 0; run < 3; ++run) {
        const auto t0 = std::chrono::steady_clock::now();
        if (std::system((shell_quote(self_executable()) + " --help >/dev/null 2>&1").c_str()) != 0)
            throw std::runtime_error("--bench-render: '" + self_executable() + " --help' failed");
        start.push_back(seconds_since(t0));
    }
    std::sort(start.begin(), start.end());
    std::printf("  of which process start (--help, shared libraries incl. LibTorch): median %.3f s\n", start[1]);
    double load[3] = {0, 0, 0};
    if (getloadavg(load, 3) > 0) std::printf("  machine load average: %.2f (wall-clock figures shrink under load; CPU ms/frame do not)\n", load[0]);
    std::printf("  goals: >= 60 fps with 5 skeletons, < 1 s per snapshot process\n");
    return 0;
}

}  // namespace tv
