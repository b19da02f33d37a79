// format.cpp: see format.h.
#include "motion/format.h"

#include <algorithm>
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

std::string printable(const std::string& text) {
    std::string out;
    for (const char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u == 0x7f) {
            char esc[5];
            std::snprintf(esc, sizeof esc, "\\x%02x", u);
            out += esc;
        } else {
            out += c;
        }
    }
    return out;
}

void drop_shared_prefix(std::vector<std::string>& names) {
    if (names.size() < 2) return;
    std::string prefix = names.front();
    for (const std::string& n : names)
        prefix.resize(static_cast<size_t>(std::mismatch(prefix.begin(), prefix.end(), n.begin(), n.end()).first - prefix.begin()));
    const size_t cut = prefix.find_last_of("_-");
    if (cut == std::string::npos) return;
    for (std::string& n : names)
        if (n.size() > cut + 1) n = n.substr(cut + 1);
}

}  // namespace tv
