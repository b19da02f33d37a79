// format.cpp: see format.h.
#include "motion/format.h"

#include <cstdarg>
#include <cstdio>

namespace tv {

std::string format(const char* fmt, ...) {
    char buffer[512];
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(buffer, sizeof buffer, fmt, args);
    va_end(args);
    return buffer;
}

}  // namespace tv
