// The page's files for `motion serve`: a fixed table from URL path to file, so a
// request's path is looked up, never joined onto a directory.
#pragma once

#include <string>

namespace motion::cli {

struct StaticFile {
  std::string path;          // the file on disk
  std::string content_type;  // e.g. "text/html; charset=utf-8"
};

// The file served at `url_path` ("/", "/viewer.js", "/three.module.js", ...); false when none is.
bool find_static_file(const std::string& url_path, StaticFile* out);

// Reads a whole file; false when it cannot be read.
bool read_static_file(const std::string& path, std::string* out);

}  // namespace motion::cli
