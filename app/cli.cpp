// cli.cpp: parsing of the temos-viz command line (see cli.h for the groups of flags).
#include "app/cli.h"

#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <set>

#include "motion/error.h"

namespace tv {
namespace {

class ArgCursor {
public:
    explicit ArgCursor(const std::vector<std::string>& args) : args_(args) {}
    bool done() const { return pos_ >= args_.size(); }
    const std::string& next() { return args_[pos_++]; }
    const std::string& value(const std::string& flag) {
        if (done()) throw InputError(flag + ": missing value");
        return next();
    }

private:
    const std::vector<std::string>& args_;
    size_t pos_ = 0;
};

long long parse_integer(const std::string& flag, const std::string& text) {
    char* end = nullptr;
    errno = 0;
    long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno == ERANGE)
        throw InputError(flag + ": expected an integer, got '" + text + "'");
    return v;
}

double parse_number(const std::string& flag, const std::string& text) {
    char* end = nullptr;
    double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v))
        throw InputError(flag + ": expected a finite number, got '" + text + "'");
    return v;
}

DurationArg parse_duration(const std::string& text) {
    DurationArg d;
    std::string number = text;
    if (!number.empty() && (number.back() == 's' || number.back() == 'f')) {
        d.in_frames = number.back() == 'f';
        number.pop_back();
    }
    d.value = parse_number("--duration", number);
    if (d.value <= 0) throw InputError("--duration: must be positive, got '" + text + "'");
    return d;
}

void parse_size(const std::string& text, int& width, int& height) {
    size_t x = text.find('x');
    if (x == std::string::npos) throw InputError("--size: expected WxH (e.g. 960x540), got '" + text + "'");
    long long w = parse_integer("--size", text.substr(0, x));
    long long h = parse_integer("--size", text.substr(x + 1));
    if (w < 16 || h < 16 || w > 8192 || h > 8192)
        throw InputError("--size: each side must be within 16..8192 pixels, got '" + text + "'");
    width = static_cast<int>(w);
    height = static_cast<int>(h);
}

}  // namespace

CliParams parse_cli(const std::vector<std::string>& args) {
    CliParams p;
    ArgCursor cur(args);
    std::set<std::string> seen;
    while (!cur.done()) {
        const std::string arg = cur.next();
        // Every option but the motion sources takes effect once: a second one would silently win.
        if (arg != "--motion" && arg != "--text" && !seen.insert(arg).second)
            throw InputError(arg + ": given twice (give it once)");
        if (arg == "-h" || arg == "--help") p.help = true;
        else if (arg == "--headless") p.headless = true;
        else if (arg == "--verbose" || arg == "-v") p.verbose = true;
        else if (arg == "--motion") p.motion_files.push_back(cur.value(arg));
        else if (arg == "--bvh-mapping") p.bvh_mapping = cur.value(arg);
        else if (arg == "--text") p.texts.push_back(cur.value(arg));
        else if (arg == "--interpolate") {
            p.interpolate.push_back(cur.value(arg));
            p.interpolate.push_back(cur.value(arg));
        }
        else if (arg == "--model") p.model_dir = cur.value(arg);
        else if (arg == "--samples") {
            long long n = parse_integer(arg, cur.value(arg));
            if (n < 1 || n > 1000) throw InputError("--samples: must be within 1..1000, got " + std::to_string(n));
            p.samples = static_cast<int>(n);
        }
        else if (arg == "--seed") p.seed = parse_integer(arg, cur.value(arg));
        else if (arg == "--fact") {
            p.fact = parse_number(arg, cur.value(arg));
            if (p.fact < 0) throw InputError("--fact: must be >= 0");
        }
        else if (arg == "--mean") p.mean = true;
        else if (arg == "--duration") p.duration = parse_duration(cur.value(arg));
        else if (arg == "--steps") {
            long long k = parse_integer(arg, cur.value(arg));
            if (k < 2 || k > 1000) throw InputError("--steps: must be within 2..1000, got " + std::to_string(k));
            p.steps = static_cast<int>(k);
        }
        else if (arg == "--spherical") p.spherical = true;
        else if (arg == "--interpolate-mean") p.interpolate_mean = true;
        else if (arg == "--bf16") p.bf16 = true;
        else if (arg == "--info") p.info = true;
        else if (arg == "--export") p.export_path = cur.value(arg);
        else if (arg == "--features") p.export_features = true;
        else if (arg == "--fps-out") {
            const std::string text = cur.value(arg);
            p.fps_out = parse_number(arg, text);
            if (!(p.fps_out >= 0.1 && p.fps_out <= 1000))
                throw InputError("--fps-out: must be within 0.1..1000 frames per second, got " + text);
        }
        else if (arg == "--exact") p.exact = true;
        else if (arg == "--clean-feet") p.clean_feet = true;
        else if (arg == "--render") p.render_path = cur.value(arg);
        else if (arg == "--frames") p.frames_dir = cur.value(arg);
        else if (arg == "--overwrite") p.overwrite = true;
        else if (arg == "--video") p.video_path = cur.value(arg);
        else if (arg == "--render-each") p.render_each = cur.value(arg);
        else if (arg == "--export-each") p.export_each = cur.value(arg);
        else if (arg == "--contact-sheet") p.contact_sheet = cur.value(arg);
        else if (arg == "--sheet-columns") {
            long long n = parse_integer(arg, cur.value(arg));
            if (n < 1 || n > 1000) throw InputError("--sheet-columns: must be within 1..1000, got " + std::to_string(n));
            p.sheet_columns = static_cast<int>(n);
        }
        else if (arg == "--frame") {
            long long f = parse_integer(arg, cur.value(arg));
            if (f < 0 || f > 100000000) throw InputError("--frame: must be within 0..100000000, got " + std::to_string(f));
            p.frame = static_cast<int>(f);
        }
        else if (arg == "--time") {
            p.time = parse_number(arg, cur.value(arg));
            if (p.time < 0) throw InputError("--time: must be >= 0");
        }
        else if (arg == "--sequence") {
            long long k = parse_integer(arg, cur.value(arg));
            if (k < 2 || k > 64) throw InputError("--sequence: must be within 2..64 poses");
            p.sequence = static_cast<int>(k);
        }
        else if (arg == "--size") {
            parse_size(cur.value(arg), p.width, p.height);
            p.size_given = true;
        }
        else if (arg == "--camera") p.camera = cur.value(arg);
        else if (arg == "--layout") {
            p.layout = cur.value(arg);
            if (p.layout != "overlay" && p.layout != "row")
                throw InputError("--layout: expected overlay or row, got '" + p.layout + "'");
        }
        else if (arg == "--bench") p.bench = true;
        else if (arg == "--bench-render") p.bench_render = true;
        else if (arg == "--bench-startup") p.bench_startup = true;
        else if (arg == "--gui-script") p.gui_script = cur.value(arg);
        else throw InputError("unknown option '" + arg + "' (see temos-viz --help)");
    }
    if (p.frame >= 0 && p.time >= 0) throw InputError("--frame and --time: give only one");
    return p;
}

const char* cli_usage() {
    return R"(temos-viz: text-to-motion (TEMOS) in a native viewer.

Usage:
  temos-viz [--model DIR]                     open the window (default model when no --model)
  temos-viz --headless SOURCE... OUTPUT... [OPTIONS]
  temos-viz train --data DIR --out BUNDLE [...]   (see temos-viz train --help)
  temos-viz eval --model BUNDLE --data DIR [...]  (see temos-viz eval --help)

Motion sources (any number, combined in order):
  --motion FILE|DIR       a BVH, NPY ([T,21,3] at 100 fps, [T,22|52,3] SMPL, [T,64] features)
                          or KIT {id}_fke.csv motion; a folder: every such file in it, sorted
  --bvh-mapping FILE      JSON joint mapping (MMM code -> BVH joint) for BVH skeletons other than
                          the built-in Bandai Namco and CMU presets
  --text "SENTENCE"       generate from text with the model
  --interpolate A B       latent interpolation; A and B are texts or motion files

Generation:
  --model DIR             model bundle (default: the default model; where it is looked for and
                          which one was found: the last line of this help)
  --samples N             samples per text, 1..1000 (default 1)
  --seed S                sampling seed (default 0; seed 0 = the release's first sample)
  --fact F                sigma multiplier (default 1)
  --mean                  use the mean latent (z = mu)
  --duration 4.8s|60f     length in seconds or in 12.5-fps frames (1..5000)
  --steps K               interpolation steps (default 5)
  --spherical             spherical instead of linear interpolation
  --interpolate-mean      interpolate mu instead of samples with a shared eps
  --bf16                  DistilBERT weights as bfloat16 (half the memory; latents within ~1e-3;
                          on AVX-512 CPUs no faster than the default float32 path)

Outputs:
  --info                  frames, fps, duration, joints, bounding box, foot skating
  --export FILE           .npy (joints float64 [T,21,3] at 100 fps, or [N,T,21,3] for N samples),
                          .glb / .gltf (skinned armature), .bvh
  --features              with .npy: export the 64-d TEMOS features instead of joints
  --fps-out F             glTF/BVH frame rate (e.g. 24, 25, 30)
  --exact                 glTF/BVH: per-joint translations too (reproduces positions exactly)
  --clean-feet            lock planted feet in place (two-bone IK on the legs) before rendering and
                          export; off by default, so raw model output is what you see. glTF records it
  --render FILE.png       a still image
  --frames DIR            every frame as a numbered PNG (DIR new or empty, or --overwrite)
  --overwrite             let --frames write into a folder that already holds files
  --video FILE.mp4        a video through ffmpeg (when installed)

Many files in one process (each --motion input on its own; one that fails is reported and the
others go on, exit code 2 when any failed; every file lands whole or not at all):
  --render-each DIR       DIR/<name>.png, a still of each input
  --export-each PATTERN   an export of each input, "{name}" replaced by its name
                          (e.g. out/{name}.glb; the extension chooses the format)
  --contact-sheet FILE    one PNG with a captioned still of every input in a grid (cells of
                          --size, default 320x180)
  --sheet-columns N       columns of the contact sheet (default: about square)

Rendering:
  --frame N | --time S    which frame (default: the middle one)
  --sequence K            K evenly spaced poses in one still
  --size WxH              image size (default 960x540)
  --camera C              auto | follow | front | side | top | orbit:AZ,EL,DIST
  --layout overlay|row    several motions overlaid or side by side
  --verbose               print the GL renderer and timings

Benchmarks:
  --bench                 model inference benchmark
  --bench-render          offscreen rendering benchmark
  --bench-startup         whole-process times of file and model commands (medians of 5 runs);
                          with --motion DIR also bulk stills per second over its files
  --gui-script FILE       drive the window from a script, then exit (with --bench: GUI frame
                          times; see app/state/gui_script.h, tests/app/gui_bench.script)

Exit codes: 0 success, 2 bad usage or bad input, 1 other failure.
)";
}

}  // namespace tv
