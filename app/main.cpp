// main.cpp: the temos-viz executable. Parses the command line and dispatches to one front end;
// turns InputError into exit code 2 and any other failure into exit code 1.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/commands.h"
#include "app/model_commands.h"
#include "model/default_model.h"
#include "motion/error.h"

namespace {

int dispatch(const std::vector<std::string>& args) {
    if (!args.empty() && args[0] == "train") return tv::training_commands().run_train({args.begin() + 1, args.end()});
    if (!args.empty() && args[0] == "eval") return tv::training_commands().run_eval({args.begin() + 1, args.end()});
    const tv::CliParams params = tv::parse_cli(args);
    if (params.help) {
        std::fputs(tv::cli_usage(), stdout);
        std::fputs(("\n" + tv::default_model_help_line()).c_str(), stdout);
        return 0;
    }
    if (params.bench_render) return tv::run_bench_render(params);
    if (params.bench_startup) return tv::run_bench_startup(params);
    if (params.bench && params.gui_script.empty()) return tv::model_commands().run_bench_inference(params);
    if (params.headless) return tv::run_headless(params);
    return tv::model_commands().run_gui(params);
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return dispatch(std::vector<std::string>(argv + 1, argv + argc));
    } catch (const tv::InputError& e) {
        std::fprintf(stderr, "temos-viz: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "temos-viz: error: %s\n", e.what());
        return 1;
    }
}
