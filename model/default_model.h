// default_model.h: where the shipped default model bundle is, so `--model` can be omitted (torch-free).
//
// Used by the CLI (app/generate_cli.cpp), the GUI and `temos-viz eval` when no --model is given.
// The default model is the bundle committed under assets/default-model/ (trained on the Bandai Namco
// Research Motion Dataset with GloVe text vectors; see assets/MODEL_CARD.md).
#pragma once

#include <string>
#include <vector>

namespace tv {

// The directory of the running executable ("" when it cannot be determined).
std::string executable_dir();

// The source tree the executable was built from: the nearest ancestor of the executable's directory
// (or of the current directory) that holds assets/MODEL_CARD.md or model/default_model.h, else the
// tree CMake configured this build from while it still holds them (a build folder anywhere). "" if
// none.
std::string source_tree_root();

// Where the default bundle is looked for, in order: $TEMOS_VIZ_DEFAULT_MODEL (when set);
// <exe dir>/assets/default-model; <exe dir>/../share/temos-viz/default-model (what `cmake --install`
// lays out); <source tree>/assets/default-model.
std::vector<std::string> default_model_candidates();

// The first candidate that holds config.json, or "" when none does.
std::string default_model_dir();

// default_model_dir(), or an InputError listing where it looked and saying that --model DIR is needed.
std::string default_model_dir_or_throw();

// The end of --help: "default model: DIR" (or "not found") and where it was looked for.
std::string default_model_help_line();

}  // namespace tv
