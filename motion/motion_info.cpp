// TEMPORARY scaffold: completed by issue 2.
#include "motion/motion_info.h"
namespace tv {
std::string format_motion_info(const Motion& motion) { return std::to_string(motion.frames()) + " frames\n"; }
}  // namespace tv
