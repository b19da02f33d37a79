// model_commands.h: the front ends that run the network. They live in libtemos-viz-model.so, with
// the model and training layers and the window, and the temos-viz program opens that library only
// when a command needs one of them (model_commands() below): importing, inspecting, rendering and
// exporting motion files never maps LibTorch, which would cost most of such a command's time.
//
// Tests link these functions directly (tv_app_model); the program reaches them through the table.
#pragma once

#include <string>
#include <vector>

#include "app/cli.h"
#include "motion/motion.h"

namespace tv {

// Motions generated from --text / --interpolate with the model (generate_cli.cpp).
std::vector<Motion> generate_motions(const CliParams& params);
// `temos-viz train ...` and `temos-viz eval ...` (train_cli.cpp).
int run_train(const std::vector<std::string>& args);
int run_eval(const std::vector<std::string>& args);
// --bench: inference latency against PyTorch eager (bench_cli.cpp).
int run_bench_inference(const CliParams& params);
// The GLFW + Dear ImGui window (gui_main.cpp).
int run_gui(const CliParams& params);

// The same functions as the library hands them to the program.
struct ModelCommands {
    std::vector<Motion> (*generate_motions)(const CliParams&);
    int (*run_train)(const std::vector<std::string>&);
    int (*run_eval)(const std::vector<std::string>&);
    int (*run_bench_inference)(const CliParams&);
    int (*run_gui)(const CliParams&);
};

// Opens libtemos-viz-model.so on first use: beside the program, then in ../lib/temos-viz (after
// cmake --install), then where this build put it. Throws std::runtime_error naming every place
// tried and the loader's message when it cannot be opened.
const ModelCommands& model_commands();

// The library's one exported symbol, the table above (model_library_entry.cpp).
extern "C" const ModelCommands* temos_viz_model_commands();

}  // namespace tv
