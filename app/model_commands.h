// model_commands.h: the front ends that run the network, in two libraries that the temos-viz
// program opens only when a command needs them (model_commands(), training_commands() below):
//   libtemos-viz-model.so   generation, the inference benchmark and the window (model layer,
//                           session, GUI), so importing, inspecting, rendering and exporting
//                           motion files never maps LibTorch, which would cost most of their time;
//   libtemos-viz-train.so   training and evaluation (the training layer on the model layer), so
//                           the window and generation never load the trainer.
//
// Tests link these functions directly (tv_app_model, tv_app_training); the program reaches them
// through the tables.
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

// The same functions as the libraries hand them to the program.
struct ModelCommands {
    std::vector<Motion> (*generate_motions)(const CliParams&);
    int (*run_bench_inference)(const CliParams&);
    int (*run_gui)(const CliParams&);
};
struct TrainingCommands {
    int (*run_train)(const std::vector<std::string>&);
    int (*run_eval)(const std::vector<std::string>&);
};

// Open their library on first use: beside the program, then in ../lib/temos-viz (after cmake
// --install), then where this build put it. Throw std::runtime_error naming every place tried and
// the loader's message when it cannot be opened.
const ModelCommands& model_commands();
const TrainingCommands& training_commands();

// Each library's one exported symbol, its table (model_library_entry.cpp, training_library_entry.cpp).
extern "C" const ModelCommands* temos_viz_model_commands();
extern "C" const TrainingCommands* temos_viz_training_commands();

}  // namespace tv
