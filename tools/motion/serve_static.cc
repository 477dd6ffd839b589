// The page's files (serve_static.h): tools/motion/web/ and three.js from its npm
// install there (scripts/setup), found through MOTION_WEB_DIR (set by CMake) or
// $MOTION_WEB_DIR.
#include "serve_static.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace motion::cli {
namespace {

std::string web_dir() {
  const char* env = std::getenv("MOTION_WEB_DIR");
  return env && *env ? env : MOTION_WEB_DIR;
}

struct Entry {
  const char* url;
  const char* file;  // under web_dir()
  const char* type;
};

const Entry kFiles[] = {
    {"/", "index.html", "text/html; charset=utf-8"},
    {"/index.html", "index.html", "text/html; charset=utf-8"},
    {"/viewer.css", "viewer.css", "text/css; charset=utf-8"},
    {"/viewer.js", "viewer.js", "text/javascript; charset=utf-8"},
    {"/player.js", "player.js", "text/javascript; charset=utf-8"},
    {"/three.module.js", "node_modules/three/build/three.module.js", "text/javascript; charset=utf-8"},
};

}  // namespace

bool find_static_file(const std::string& url_path, StaticFile* out) {
  for (const Entry& e : kFiles) {
    if (url_path != e.url) continue;
    out->path = web_dir() + "/" + e.file;
    out->content_type = e.type;
    return true;
  }
  return false;
}

bool read_static_file(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  *out = ss.str();
  return static_cast<bool>(in) || in.eof();
}

}  // namespace motion::cli
