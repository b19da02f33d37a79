// TEMPORARY scaffold: replaced by the work of issue 2.
#include <stdexcept>
#include "app/commands.h"
namespace tv {
void check_export_request(const CliParams&) {}
void export_motions(const std::vector<Motion>&, const CliParams&) { throw std::runtime_error("--export: not built yet (issue 2/7)"); }
}  // namespace tv
