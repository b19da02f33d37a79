// model_library.cpp: opens libtemos-viz-model.so when a command first needs the network (see
// model_commands.h).
#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/model_commands.h"

namespace tv {
namespace {

constexpr const char* kLibraryName = "libtemos-viz-model.so";

std::string program_dir() {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::string() : exe.parent_path().string();
}

std::vector<std::string> candidates() {
    std::vector<std::string> out;
    const std::string dir = program_dir();
    if (!dir.empty()) {
        out.push_back(dir + "/" + kLibraryName);
        out.push_back(dir + "/../lib/temos-viz/" + kLibraryName);
    }
    // Where this build wrote it, for a program copied elsewhere (unless that is the first place).
    if (out.empty() || out.front() != TEMOS_VIZ_BUILT_MODEL_LIBRARY) out.push_back(TEMOS_VIZ_BUILT_MODEL_LIBRARY);
    return out;
}

const ModelCommands& open_library() {
    std::string tried;
    for (const std::string& path : candidates()) {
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
        using Entry = const ModelCommands* (*)();
        auto entry = reinterpret_cast<Entry>(dlsym(handle, "temos_viz_model_commands"));
        if (!entry) {
            tried += "\n  " + path + ": no temos_viz_model_commands (" + dlerror() + ")";
            continue;
        }
        return *entry();
    }
    throw std::runtime_error(std::string("cannot open the model layer ") + kLibraryName + ", tried:" + tried);
}

}  // namespace

const ModelCommands& model_commands() {
    static const ModelCommands& commands = open_library();
    return commands;
}

}  // namespace tv
