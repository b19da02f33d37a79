// file_io.h: whole-file reads and crash-safe writes shared by every importer and exporter.
//
// Every output of the project goes through write_file_atomically, so a failed or interrupted
// export never leaves a half-written file: data goes to a temporary file in the same directory,
// which is renamed over the target only once it is complete (or, inside an OutputTransaction,
// once every output of the command is complete: output_transaction.h).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace tv {

// The largest file read_file accepts (the biggest real inputs, converted checkpoints and the GloVe
// package, are a few hundred MB).
constexpr unsigned long long kMaxInputBytes = 4ULL << 30;

// Reads a whole file; throws InputError naming the path when it is missing, unreadable, not a
// regular file (a FIFO would block, a device never end) or larger than kMaxInputBytes.
std::string read_file(const std::string& path);

// Writes `bytes` to `path` via a temporary file + rename (output_transaction.h). Throws InputError
// (naming the path) when the directory does not exist, the path is a directory, or it is not
// writable, or the write fails (a full disk).
void write_file_atomically(const std::string& path, const std::string& bytes);

// Checks up front that `path` could be written (parent directory exists and is writable, path is
// not a directory, nor an existing symlink, FIFO or device), so commands can refuse before doing
// expensive work. Throws InputError.
void check_output_path(const std::string& path);

// Throws InputError when one of `outputs` is the same file as one of `inputs` (same device and
// inode, symlinks resolved): an export over its own source would destroy it. Empty outputs are
// skipped. Each file is looked up once, so a bulk request's thousands of inputs stay cheap.
void check_outputs_are_not_inputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs);

// Lower-case extension with the dot (".npy"), or "" when there is none.
std::string file_extension(const std::string& path);

}  // namespace tv
