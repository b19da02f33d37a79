// motion_info.h: the human-readable summary printed by `--info`.
// TEMPORARY scaffold: completed by issue 2.
#pragma once
#include <string>
#include "motion/motion.h"
namespace tv {
std::string format_motion_info(const Motion& motion);
}  // namespace tv
