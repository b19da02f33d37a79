// default_model.h: where the shipped default model bundle is, so `--model` can be omitted (torch-free).
//
// Used by the CLI (app/generate_cli.cpp), the GUI and `temos-viz eval` when no --model is given.
// The default model is the bundle committed under assets/default-model/ (trained on the Bandai Namco
// Research Motion Dataset with GloVe text vectors; see assets/MODEL_CARD.md).
#pragma once

#include <string>

namespace tv {

// The directory of the running executable ("" when it cannot be determined).
std::string executable_dir();

// The source tree the executable was built from: the nearest ancestor of the executable's directory
// (or of the current directory) that holds assets/MODEL_CARD.md or model/default_model.h. "" if none.
std::string source_tree_root();

// The default bundle directory. Search order: $TEMOS_VIZ_DEFAULT_MODEL; <exe dir>/assets/default-model;
// <exe dir>/../share/temos-viz/default-model; <source tree>/assets/default-model. A candidate counts
// when it contains config.json. Returns "" when none is found.
std::string default_model_dir();

// default_model_dir(), or InputError explaining where it looked and that --model DIR is needed.
std::string default_model_dir_or_throw();

}  // namespace tv
