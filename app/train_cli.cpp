// TEMPORARY scaffold: replaced by the work of issue 5.
#include <stdexcept>
#include "app/commands.h"
namespace tv {
int run_train(const std::vector<std::string>&) { throw std::runtime_error("train: not built yet (issue 5)"); }
int run_eval(const std::vector<std::string>&) { throw std::runtime_error("eval: not built yet (issue 5)"); }
}  // namespace tv
