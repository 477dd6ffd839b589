// The JSON and binary API of `motion serve` (docs/viewer.md), independent of
// the HTTP server: each call takes the request's query parameters and gives a
// response. Names from requests are bound as SQL parameters only, never used
// as paths; sizes and ranges are bounded; every failure is a 4xx or 5xx with
// a JSON body {"error": "..."}.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "library_db.h"

namespace motion::cli {

struct ApiResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::map<std::string, std::string> headers;
};

using ApiParams = std::map<std::string, std::string>;

// Largest positions response (float32 x 3 per node and frame) and clip list.
inline constexpr std::size_t kMaxPositionBytes = 64u << 20;
inline constexpr int kMaxClipList = 10000;
inline constexpr std::size_t kMaxParamLength = 1024;
inline constexpr std::size_t kMaxCachedThumbnails = 1024;

// A JSON error response.
ApiResponse api_error(int status, const std::string& message);

class LibraryApi {
 public:
  // Opens `db_path` read-only with the extension; fails unless `table` is a motion_library table.
  static StatusOr<std::unique_ptr<LibraryApi>> open(const std::string& db_path, const std::string& table);

  // GET /api/clips[?q=TEXT][&limit=N]: the clips (name, header facts, user columns) by
  // name; q keeps those whose name or a user column contains TEXT (case-insensitive).
  ApiResponse clips(const ApiParams& p);
  // GET /api/clip?name=N: one clip's header facts, user columns, skeleton and preview level.
  ApiResponse clip(const ApiParams& p);
  // GET /api/positions?name=N[&level=L][&from=A][&to=B]: world positions of every node
  // for the frames k x 2^L in A..B, float32 little endian, frame-major (x, y, z).
  ApiResponse positions(const ApiParams& p);
  // GET /api/thumbnail?name=N[&poses=K][&width=W][&height=H][&view=V]: a PNG filmstrip
  // drawn from the clip's coarse preview.
  ApiResponse thumbnail(const ApiParams& p);

 private:
  LibraryApi(std::unique_ptr<LibraryDb> db, std::string table, std::vector<std::string> user_columns)
      : db_(std::move(db)), table_(std::move(table)), user_columns_(std::move(user_columns)) {}
  struct Facts;
  bool find(const std::string& name, Facts* out, ApiResponse* error);
  bool read_clip(const std::string& name, int level, std::string* stream, ApiResponse* error);

  std::mutex mutex_;  // one connection, one request at a time
  // Filmstrips drawn so far, by clip name, content hash and options (at most kMaxCachedThumbnails).
  std::mutex cache_mutex_;
  std::map<std::string, std::string> thumbnails_;
  std::unique_ptr<LibraryDb> db_;
  std::string table_;
  std::vector<std::string> user_columns_;
};

}  // namespace motion::cli
