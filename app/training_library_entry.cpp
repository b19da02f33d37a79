// training_library_entry.cpp: what libtemos-viz-train.so exports (see model_commands.h).
#include "app/model_commands.h"

namespace tv {

extern "C" __attribute__((visibility("default"))) const TrainingCommands* temos_viz_training_commands() {
    static const TrainingCommands commands{run_train, run_eval};
    return &commands;
}

}  // namespace tv
