// TEMPORARY scaffold: replaced by the work of issue 4.
#include <stdexcept>
#include "app/commands.h"
namespace tv {
std::vector<Motion> generate_motions(const CliParams&) { throw std::runtime_error("--text: not built yet (issue 4)"); }
}  // namespace tv
