// model_library_entry.cpp: what libtemos-viz-model.so exports (see model_commands.h).
#include "app/model_commands.h"

namespace tv {

extern "C" __attribute__((visibility("default"))) const ModelCommands* temos_viz_model_commands() {
    static const ModelCommands commands{generate_motions, run_bench_inference, run_gui};
    return &commands;
}

}  // namespace tv
