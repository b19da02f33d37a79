// commands.h: the entry points of the temos-viz program that work on motion files, one per front
// end (the ones that run the network are in model_commands.h).
//
// main.cpp parses the command line and hands over to exactly one of these; each lives in its own
// file of app/ and is a thin layer over the motion and renderer libraries.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "app/cli.h"
#include "motion/export_file.h"
#include "motion/motion.h"
#include "renderer/headless_renderer.h"
#include "renderer/scene.h"

namespace tv {

// --headless: gather the motion sources, then produce the requested outputs (headless.cpp).
int run_headless(const CliParams& params);

// --bench-render: offscreen frames per second (render_cli.cpp).
int run_bench_render(const CliParams& params);

// --export FILE, chosen by extension (export_cli.cpp).
ExportFileOptions export_options(const CliParams& params);  // --features, --exact, --fps-out
void check_export_request(const CliParams& params);
void export_motions(const std::vector<Motion>& motions, const CliParams& params);

// --render / --frames / --video (render_cli.cpp).
void check_render_request(const CliParams& params);
void render_motions(const std::vector<Motion>& motions, const CliParams& params);
// The scene of a --render still: the motions named, tinted and laid out as --render does, at the
// time --frame / --time ask for (InputError when out of range), else the middle frame.
Scene still_scene(const std::vector<Motion>& motions, const CliParams& params);
// That scene drawn at --size with --camera (what --render writes).
Image render_still(HeadlessRenderer& renderer, const Scene& scene, const CliParams& params);

// --render-each / --export-each / --contact-sheet: every --motion input on its own (bulk_cli.cpp).
bool wants_bulk(const CliParams& params);
int run_bulk(const CliParams& params);

// --bench-startup: whole-process times and bulk stills per second (bench_startup_cli.cpp).
int run_bench_startup(const CliParams& params);

// The motion files a --motion argument names: the file itself, or a folder's motion files, sorted.
std::vector<std::string> expand_motion_inputs(const std::vector<std::string>& args);

// Seconds from t0 to now, for the timings the commands print (render_cli.cpp).
double seconds_since(std::chrono::steady_clock::time_point t0);

}  // namespace tv
