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
    if (is_root(TEMOS_VIZ_CONFIGURED_SOURCE_DIR)) return TEMOS_VIZ_CONFIGURED_SOURCE_DIR;
    return "";
}

std::vector<std::string> default_model_candidates() {
    std::vector<std::string> out;
    if (const char* env = std::getenv("TEMOS_VIZ_DEFAULT_MODEL"); env && *env) out.push_back(env);
    if (const std::string exe = executable_dir(); !exe.empty()) {
        out.push_back((fs::path(exe) / "assets" / "default-model").string());
        out.push_back((fs::path(exe).parent_path() / "share" / "temos-viz" / "default-model").string());
    }
    if (const std::string root = source_tree_root(); !root.empty())
        out.push_back((fs::path(root) / "assets" / "default-model").string());
    return out;
}

std::string default_model_dir() {
    std::error_code ec;
    for (const std::string& dir : default_model_candidates())
        if (fs::is_regular_file(fs::path(dir) / "config.json", ec)) return dir;
    return "";
}

namespace {

std::string joined_candidates() {
    std::string out;
    for (const std::string& dir : default_model_candidates()) out += (out.empty() ? "" : ", ") + dir;
    return out.empty() ? "nowhere: the executable's folder is unknown" : out;
}

}  // namespace

std::string default_model_dir_or_throw() {
    const std::string dir = default_model_dir();
    if (dir.empty())
        throw InputError("--model: no model given and no default model found (looked at " + joined_candidates() +
                         "); pass --model DIR (a bundle converted with tools/convert_temos_checkpoint.py or trained "
                         "with `temos-viz train`)");
    return dir;
}

std::string default_model_help_line() {
    const std::string dir = default_model_dir();
    return "default model: " + (dir.empty() ? std::string("not found") : dir) + "\n  (looked for at " +
           joined_candidates() + ", in that order; $TEMOS_VIZ_DEFAULT_MODEL first when set)\n";
}

}  // namespace tv
