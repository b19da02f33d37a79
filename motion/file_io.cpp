// file_io.cpp: whole-file reads and write-to-temporary-then-rename.
#include "motion/file_io.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "motion/error.h"
#include "motion/output_transaction.h"

namespace tv {

namespace fs = std::filesystem;

void throw_input_error(const std::string& path, int line, const std::string& message) {
    std::string where = path;
    if (line > 0) where += ":" + std::to_string(line);
    throw InputError(where + ": " + message);
}

std::string read_file(const std::string& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw_input_error(path, 0, "is a directory, expected a file");
    // A FIFO would block forever and a device (/dev/zero) never ends: only regular files are read.
    const fs::file_status st = fs::status(path, ec);
    if (!ec && fs::exists(st) && !fs::is_regular_file(st))
        throw_input_error(path, 0, "is not a regular file (a FIFO, device or socket), expected a file");
    const auto size = fs::file_size(path, ec);
    if (!ec && size > kMaxInputBytes)
        throw_input_error(path, 0, "is " + std::to_string(size >> 20) + " MiB, more than the " +
                                       std::to_string(kMaxInputBytes >> 20) + " MiB an input may have");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw_input_error(path, 0, std::string("cannot open: ") + std::strerror(errno));
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw_input_error(path, 0, "read error");
    return ss.str();
}

void check_output_path(const std::string& path) {
    if (path.empty()) throw InputError("output path is empty");
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw_input_error(path, 0, "is a directory, expected a file name");
    // Replacing a symlink, FIFO or device with a regular file is never what was meant.
    const fs::file_status st = fs::symlink_status(path, ec);
    if (!ec && fs::exists(st) && !fs::is_regular_file(st))
        throw_input_error(path, 0, "exists and is not a regular file (a symlink, FIFO or device); remove it or "
                                   "choose another name");
    fs::path parent = fs::path(path).parent_path();
    if (parent.empty()) parent = ".";
    if (!fs::is_directory(parent, ec))
        throw_input_error(path, 0, "output directory '" + parent.string() + "' does not exist");
    if (::access(parent.c_str(), W_OK) != 0)
        throw_input_error(path, 0, "output directory '" + parent.string() + "' is not writable");
}

void check_outputs_are_not_inputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs) {
    std::map<std::pair<dev_t, ino_t>, std::string> input_files;
    for (const std::string& input : inputs) {
        struct stat st {};
        if (::stat(input.c_str(), &st) == 0) input_files.emplace(std::make_pair(st.st_dev, st.st_ino), input);
    }
    for (const std::string& output : outputs) {
        struct stat st {};
        if (output.empty() || ::stat(output.c_str(), &st) != 0) continue;
        const auto it = input_files.find({st.st_dev, st.st_ino});
        if (it != input_files.end())
            throw_input_error(output, 0, "is also an input ('" + it->second + "'); writing it would destroy the input");
    }
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
    check_output_path(path);
    write_output_file(path, bytes);
}

std::string file_extension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

}  // namespace tv
