// TEMPORARY scaffold: replaced by the work of issue 4.
#include <stdexcept>
#include "app/commands.h"
namespace tv {
int run_bench_inference(const CliParams&) { throw std::runtime_error("--bench: not built yet (issue 4)"); }
}  // namespace tv
