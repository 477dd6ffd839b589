#include "cli_io.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "motion/bvh.h"

namespace motion::cli {

std::string input_name(const std::string& path) { return is_stdio(path) ? "<stdin>" : path; }

StatusOr<std::string> read_input(const std::string& path) {
  if (!is_stdio(path)) return read_file(path);
  std::string out;
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, stdin)) > 0) out.append(buf, n);
  if (std::ferror(stdin)) return Status(ErrorCode::kIo, "<stdin>: read error");
  return out;
}

Status check_output(const std::string& path, bool binary, bool force) {
  if (is_stdio(path)) {
    if (binary && isatty(fileno(stdout))) {
      return Status(ErrorCode::kIo, "stdout is a terminal: refusing to write a binary stream to it (redirect it)");
    }
    return Status();
  }
  std::error_code ec;
  if (!force && std::filesystem::symlink_status(path, ec).type() != std::filesystem::file_type::not_found && !ec) {
    return Status(ErrorCode::kIo, path + ": already exists; -f overwrites it");
  }
  return Status();
}

Status write_output(const std::string& path, std::string_view bytes) {
  const bool to_stdout = is_stdio(path);
  std::FILE* f = to_stdout ? stdout : std::fopen(path.c_str(), "wb");
  const std::string name = to_stdout ? "<stdout>" : path;
  if (!f) return Status(ErrorCode::kIo, name + ": cannot open for writing");
  bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  ok = (to_stdout ? std::fflush(f) == 0 : std::fclose(f) == 0) && ok;
  return ok ? Status() : Status(ErrorCode::kIo, name + ": write error");
}

}  // namespace motion::cli
