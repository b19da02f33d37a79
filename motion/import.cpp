// TEMPORARY scaffold: completed by the BVH/NPY import work of issue 2.
#include "motion/import.h"
#include "motion/error.h"
namespace tv {
Motion load_motion_file(const std::string& path) { throw_input_error(path, 0, "import not built yet"); }
}  // namespace tv
