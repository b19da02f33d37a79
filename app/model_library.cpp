// model_library.cpp: opens libtemos-viz-model.so or libtemos-viz-train.so when a command first
// needs it (see model_commands.h).
#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/model_commands.h"

namespace tv {
namespace {

std::string program_dir() {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::string() : exe.parent_path().string();
}

std::vector<std::string> candidates(const std::string& name) {
    std::vector<std::string> out;
    const std::string dir = program_dir();
    if (!dir.empty()) {
        out.push_back(dir + "/" + name);
        out.push_back(dir + "/../lib/temos-viz/" + name);
    }
    // Where this build wrote it, for a program copied elsewhere (unless that is the first place).
    const std::string built = std::string(TEMOS_VIZ_BUILT_LIBRARY_DIR) + "/" + name;
    if (out.empty() || out.front() != built) out.push_back(built);
    return out;
}

// The table `symbol` of library `name`.
const void* open_library(const std::string& name, const char* symbol) {
    std::string tried;
    for (const std::string& path : candidates(name)) {
        std::error_code ec;
        if (!std::filesystem::exists(path, ec)) {
            tried += "\n  " + path + " (not there)";
            continue;
        }
        // RTLD_LOCAL: LibTorch's symbols stay inside the library; RTLD_NOW: a broken installation
        // fails here, with the loader's message, not halfway through a command.
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            tried += "\n  " + path + ": " + dlerror();
            continue;
        }
        using Entry = const void* (*)();
        auto entry = reinterpret_cast<Entry>(dlsym(handle, symbol));
        if (!entry) {
            tried += "\n  " + path + ": no " + symbol + " (" + dlerror() + ")";
            continue;
        }
        return entry();
    }
    throw std::runtime_error("cannot open " + name + ", tried:" + tried);
}

}  // namespace

const ModelCommands& model_commands() {
    static const auto* commands =
        static_cast<const ModelCommands*>(open_library("libtemos-viz-model.so", "temos_viz_model_commands"));
    return *commands;
}

const TrainingCommands& training_commands() {
    static const auto* commands =
        static_cast<const TrainingCommands*>(open_library("libtemos-viz-train.so", "temos_viz_training_commands"));
    return *commands;
}

}  // namespace tv
