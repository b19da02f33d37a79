// cli.h: the temos-viz command line: one params struct, one parse function, one usage text.
//
// Flags fall into three groups that stay independent of each other:
//   motion sources   --motion FILE, --text "...", --interpolate A B   (what to show or export)
//   generation       --model, --samples, --seed, --fact, --mean, --duration, --steps, --spherical
//   outputs          --info, --export FILE, --render FILE, --frames DIR, --video FILE
//   rendering        --frame, --time, --sequence, --size, --camera, --layout, --verbose
// `temos-viz train ...` and `temos-viz eval ...` are subcommands with their own flags.
#pragma once

#include <string>
#include <vector>

namespace tv {

// A duration as the user gave it: "4.8s" (seconds) or "60f" (12.5-fps frames). value < 0: unset.
struct DurationArg {
    double value = -1.0;
    bool in_frames = false;
};

struct CliParams {
    bool help = false;
    bool headless = false;
    bool verbose = false;

    // Motion sources.
    std::vector<std::string> motion_files;
    std::vector<std::string> texts;
    std::vector<std::string> interpolate;  // exactly two when given: texts or motion files
    std::string bvh_mapping;               // --bvh-mapping FILE: JSON joint mapping for BVH motions

    // Generation.
    std::string model_dir;  // empty: the embedded default model
    int samples = 1;
    long long seed = 0;
    double fact = 1.0;
    bool mean = false;
    DurationArg duration;
    int steps = 5;
    bool spherical = false;
    bool interpolate_mean = false;  // interpolate mu instead of shared-eps samples
    bool bf16 = false;              // --bf16: DistilBERT weights as bfloat16 (faster, not bit-exact)

    // Outputs.
    bool info = false;
    std::string export_path;  // .npy .glb .gltf .bvh
    bool export_features = false;
    double fps_out = 0.0;     // 0: the motion's own rate (glTF/BVH); NPY joints are always 100 fps
    bool exact = false;       // glTF/BVH: per-joint translations too
    bool clean_feet = false;  // --clean-feet: lock planted feet (motion/foot_cleanup.h) before any output
    std::string render_path;
    std::string frames_dir;
    bool overwrite = false;  // --frames into a non-empty folder
    std::string video_path;
    // Many inputs in one process (app/bulk_cli.cpp): per-input outputs and a contact sheet.
    std::string render_each;    // --render-each DIR: DIR/<name>.png per --motion input
    std::string export_each;    // --export-each PATTERN: "{name}" replaced by each input's name
    std::string contact_sheet;  // --contact-sheet FILE.png: one captioned still per input
    int sheet_columns = 0;      // 0: about square

    // Rendering.
    int frame = -1;           // -1: middle frame
    double time = -1.0;       // seconds, -1: unset
    int sequence = 0;         // K poses in one still; 0: off
    int width = 960;
    int height = 540;
    bool size_given = false;  // --size on the command line (the contact sheet's cells default smaller)
    std::string camera = "auto";
    std::string layout = "overlay";

    // Benchmarks and test hooks.
    bool bench = false;         // --bench: model inference benchmark (or GUI frame times with --gui-script)
    bool bench_render = false;  // --bench-render
    bool bench_startup = false; // --bench-startup
    std::string gui_script;     // --gui-script FILE: drive the window from a script, then exit

    std::vector<std::string> unknown_for_subcommand;
};

// Parses argv[1..]. Throws InputError with a message naming the flag for anything malformed.
CliParams parse_cli(const std::vector<std::string>& args);

// The full usage text printed by --help.
const char* cli_usage();

}  // namespace tv
