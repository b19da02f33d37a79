// default_model.cpp: locating the shipped default model (see default_model.h).
#include "model/default_model.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "motion/error.h"

namespace fs = std::filesystem;

namespace tv {

std::string executable_dir() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return "";
    return exe.parent_path().string();
}

std::string source_tree_root() {
    const auto is_root = [](const fs::path& p) {
        std::error_code ec;
        return fs::is_regular_file(p / "assets" / "MODEL_CARD.md", ec) ||
               fs::is_regular_file(p / "model" / "default_model.h", ec);
    };
    for (const std::string& start : {executable_dir(), fs::current_path().string()}) {
        if (start.empty()) continue;
        for (fs::path p = fs::path(start); !p.empty(); p = p.parent_path()) {
            if (is_root(p)) return p.string();
            if (p == p.parent_path()) break;
        }
    }
    return "";
}

std::string default_model_dir() {
    std::error_code ec;
    const auto ok = [&](const fs::path& p) { return fs::is_regular_file(p / "config.json", ec); };
    if (const char* env = std::getenv("TEMOS_VIZ_DEFAULT_MODEL"); env && *env && ok(env)) return env;
    const std::string exe = executable_dir();
    if (!exe.empty()) {
        if (ok(fs::path(exe) / "assets" / "default-model")) return (fs::path(exe) / "assets" / "default-model").string();
        const fs::path share = fs::path(exe).parent_path() / "share" / "temos-viz" / "default-model";
        if (ok(share)) return share.string();
    }
    const std::string root = source_tree_root();
    if (!root.empty() && ok(fs::path(root) / "assets" / "default-model"))
        return (fs::path(root) / "assets" / "default-model").string();
    return "";
}

std::string default_model_dir_or_throw() {
    const std::string dir = default_model_dir();
    if (dir.empty())
        throw InputError(
            "--model: no model given and the default model was not found (looked at $TEMOS_VIZ_DEFAULT_MODEL, "
            "assets/default-model next to the executable and in the source tree); pass --model DIR");
    return dir;
}

}  // namespace tv
