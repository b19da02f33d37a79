// format.h: printf-style formatting into a std::string.
//
// Used where text is laid out in columns or with fixed precision: `--info` (motion/motion_info.cpp)
// and the window's labels (app/gui/gui_app.cpp). Lines longer than 511 bytes are cut.
#pragma once

#include <string>

namespace tv {

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

}  // namespace tv
