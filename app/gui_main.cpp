// TEMPORARY scaffold: replaced by the work of issue 6.
#include <stdexcept>
#include "app/commands.h"
namespace tv {
int run_gui(const CliParams&) { throw std::runtime_error("the window is not built yet (issue 6)"); }
}  // namespace tv
