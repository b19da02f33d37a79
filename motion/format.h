// format.h: printf-style formatting into a std::string, and small text helpers for names.
//
// Used where text is laid out in columns or with fixed precision: `--info` (motion/motion_info.cpp)
// and the window's labels (app/gui/). Lines longer than 511 bytes are cut. Also the
// escaping of user text that is echoed in messages.
#pragma once

#include <string>
#include <vector>

namespace tv {

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

// `text` safe to echo to a terminal: control characters (bytes below 0x20 and 0x7f, e.g. an escape
// sequence or a carriage return hidden in a prompt) become \xNN; UTF-8 passes unchanged.
std::string printable(const std::string& text);

// Names of many files of one data set share a long prefix ("dataset-1_walk_..."): drops the prefix
// that all of `names` share, up to its last '_' or '-', so each says what differs. A name that
// would become empty is kept whole; fewer than two names are left alone.
void drop_shared_prefix(std::vector<std::string>& names);

}  // namespace tv
