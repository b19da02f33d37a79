// import.h: load any supported motion file into the TEMOS frame at 12.5 fps.
// TEMPORARY scaffold: completed by the BVH/NPY import work of issue 2.
#pragma once
#include <string>
#include "motion/motion.h"
namespace tv {
Motion load_motion_file(const std::string& path);
}  // namespace tv
