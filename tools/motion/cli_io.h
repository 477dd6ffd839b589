// The commands' inputs and outputs: files, or stdin / stdout for "-".
#pragma once

#include <string>
#include <string_view>

#include "motion/status.h"

namespace motion::cli {

// "-": stdin for an input, stdout for an output.
inline bool is_stdio(const std::string& path) { return path == "-"; }

// The whole of a file, or of stdin for "-" (errors name "<stdin>").
StatusOr<std::string> read_input(const std::string& path);
// `path` as messages name it: "<stdin>" for "-".
std::string input_name(const std::string& path);

// Checked before a command works: an existing file is refused unless `force`
// ("OUT: already exists; -f overwrites it"); "-" refuses binary output when
// stdout is a terminal, as zstd does.
Status check_output(const std::string& path, bool binary, bool force);

// Writes `bytes` to a file, or to stdout for "-" (kIo on a short write).
Status write_output(const std::string& path, std::string_view bytes);

}  // namespace motion::cli
