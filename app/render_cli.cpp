// TEMPORARY scaffold: replaced by the work of issue 3.
#include <stdexcept>
#include "app/commands.h"
namespace tv {
void check_render_request(const CliParams&) {}
void render_motions(const std::vector<Motion>&, const CliParams&) { throw std::runtime_error("--render: not built yet (issue 3)"); }
int run_bench_render(const CliParams&) { throw std::runtime_error("--bench-render: not built yet (issue 3)"); }
}  // namespace tv
