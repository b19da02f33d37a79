// commands.h: the entry points of the temos-viz program that work on motion files, one per front
// end (the ones that run the network are in model_commands.h).
//
// main.cpp parses the command line and hands over to exactly one of these; each lives in its own
// file of app/ and is a thin layer over the motion and renderer libraries.
#pragma once

#include <string>
#include <vector>

#include "app/cli.h"
#include "motion/motion.h"

namespace tv {

// --headless: gather the motion sources, then produce the requested outputs (headless.cpp).
int run_headless(const CliParams& params);

// --bench-render: offscreen frames per second (render_cli.cpp).
int run_bench_render(const CliParams& params);

// --export FILE, chosen by extension (export_cli.cpp).
void check_export_request(const CliParams& params);
void export_motions(const std::vector<Motion>& motions, const CliParams& params);

// --render / --frames / --video (render_cli.cpp).
void check_render_request(const CliParams& params);
void render_motions(const std::vector<Motion>& motions, const CliParams& params);

}  // namespace tv
