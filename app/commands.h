// commands.h: the entry points of the temos-viz executable, one per front end.
//
// main.cpp parses the command line and hands over to exactly one of these; each lives in its own
// file of app/ and is a thin layer over the motion, model and renderer libraries.
#pragma once

#include <string>
#include <vector>

#include "app/cli.h"
#include "motion/motion.h"

namespace tv {

// --headless: gather the motion sources, then produce the requested outputs (headless.cpp).
int run_headless(const CliParams& params);

// The GLFW + Dear ImGui window (gui_main.cpp).
int run_gui(const CliParams& params);

// `temos-viz train ...` and `temos-viz eval ...` (train_cli.cpp).
int run_train(const std::vector<std::string>& args);
int run_eval(const std::vector<std::string>& args);

// --bench: inference latency against PyTorch eager (bench_cli.cpp).
int run_bench_inference(const CliParams& params);
// --bench-render: offscreen frames per second (render_cli.cpp).
int run_bench_render(const CliParams& params);

// Motions generated from --text / --interpolate with the model (generate_cli.cpp).
std::vector<Motion> generate_motions(const CliParams& params);

// --export FILE, chosen by extension (export_cli.cpp).
void check_export_request(const CliParams& params);
void export_motions(const std::vector<Motion>& motions, const CliParams& params);

// --render / --frames / --video (render_cli.cpp).
void check_render_request(const CliParams& params);
void render_motions(const std::vector<Motion>& motions, const CliParams& params);

}  // namespace tv
