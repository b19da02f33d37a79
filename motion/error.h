// error.h: the two kinds of failure the whole project distinguishes.
//
// InputError is the user's fault (a malformed file, a bad flag, an impossible value): the CLI prints
// its message on one line and exits with code 2. Any other exception is ours and exits with code 1.
// Messages carry their place: "file.bvh:12: expected 6 channels, found 3", "tensor 'x.weight': ...".
#pragma once

#include <stdexcept>
#include <string>

namespace tv {

class InputError : public std::runtime_error {
public:
    explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// "path:line: message" (line omitted when 0).
[[noreturn]] void throw_input_error(const std::string& path, int line, const std::string& message);

}  // namespace tv
