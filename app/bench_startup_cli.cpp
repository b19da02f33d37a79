// bench_startup_cli.cpp: `temos-viz --bench-startup [--motion DIR]`: what a user waits for, whole
// processes from exec to exit: file commands (which never open the model layer), a text snapshot
// with the default model, and bulk stills per second over a folder of motion files. Medians of 5
// runs of this same program; peak memory from the kernel's accounting of each child.
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "app/commands.h"
#include "motion/error.h"

extern char** environ;

namespace fs = std::filesystem;

namespace tv {
namespace {

struct RunFigures {
    double seconds = 0;
    double peak_mib = 0;
};

// Runs this program with `args` (output discarded); wall time and peak resident memory.
RunFigures run_self(const std::vector<std::string>& args) {
    const std::string exe = fs::read_symlink("/proc/self/exe").string();
    std::vector<std::string> argv_s = {exe};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    const auto t0 = std::chrono::steady_clock::now();
    pid_t pid = 0;
    const int err = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (err != 0) throw std::runtime_error("--bench-startup: cannot start " + exe);
    int status = 0;
    rusage usage{};
    wait4(pid, &status, 0, &usage);
    RunFigures r;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.peak_mib = usage.ru_maxrss / 1024.0;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::string line;
        for (const std::string& a : args) line += " " + a;
        throw std::runtime_error("--bench-startup: temos-viz" + line + " failed (status " + std::to_string(status) + ")");
    }
    return r;
}

RunFigures median_of(const std::vector<std::string>& args, int runs) {
    std::vector<RunFigures> all;
    for (int i = 0; i < runs; ++i) all.push_back(run_self(args));
    std::sort(all.begin(), all.end(), [](const RunFigures& a, const RunFigures& b) { return a.seconds < b.seconds; });
    return all[all.size() / 2];
}

void print_row(const char* what, const RunFigures& r) {
    std::printf("  %-44s %7.3f s  %7.0f MiB peak\n", what, r.seconds, r.peak_mib);
}

// The benchmark's scratch folder, removed however the benchmark ends.
struct ScratchDir {
    fs::path path = fs::temp_directory_path() / ("temos-viz-bench-" + std::to_string(::getpid()));
    ScratchDir() { fs::create_directories(path); }
    ~ScratchDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

}  // namespace

int run_bench_startup(const CliParams& params) {
    const std::vector<std::string> inputs = expand_motion_inputs(params.motion_files);
    const ScratchDir scratch;
    const fs::path& tmp = scratch.path;
    const std::string png = (tmp / "still.png").string();
    std::string file = inputs.empty() ? "" : inputs.front();
    constexpr int kRuns = 5;
    std::printf("whole-process times, median of %d runs (%s)\n", kRuns,
                inputs.empty() ? "a generated walk as the file" : ("first file: " + file).c_str());
    if (file.empty()) {
        file = (tmp / "walk.npy").string();
        run_self({"--headless", "--text", "a person walks forward", "--export", file});
    }
    print_row("--info of a file", median_of({"--headless", "--motion", file, "--info"}, kRuns));
    print_row("--render of a file (960x540)", median_of({"--headless", "--motion", file, "--render", png}, kRuns));
    print_row("--render of a text, default model (960x540)",
              median_of({"--headless", "--text", "a person walks forward", "--render", png}, kRuns));
    if (inputs.size() > 1) {
        // The --motion arguments as given (a folder stays one argument).
        std::vector<std::string> args = {"--headless", "--contact-sheet", (tmp / "sheet.png").string()};
        for (const std::string& in : params.motion_files) {
            args.push_back("--motion");
            args.push_back(in);
        }
        const RunFigures bulk = median_of(args, 3);
        std::printf("bulk: %zu files, 320x180 stills into one contact sheet, median of 3: %.2f s, %.1f clips per second, "
                    "%.0f MiB peak\n",
                    inputs.size(), bulk.seconds, inputs.size() / bulk.seconds, bulk.peak_mib);
    }
    return 0;
}

}  // namespace tv
