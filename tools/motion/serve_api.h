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
// Content search: the most rows /api/search gives (default kDefaultSearchRows), and
// /api/nearest's k (motion_nearest's own limit) and its frame window for `exclude`.
inline constexpr int kMaxSearchRows = 10000;
inline constexpr int kDefaultSearchRows = 1000;
inline constexpr int kMaxNearestK = 1000;
inline constexpr long kMaxExcludeWindow = 1L << 30;

// A JSON error response.
ApiResponse api_error(int status, const std::string& message);

class LibraryApi {
 public:
  // Opens `db_path` read-only with the extension; fails unless `table` is a motion_library
  // table. `compare_path`, when not empty, is a second library (same table name) whose
  // clips the side-by-side mode shows against the first's (`source=compare`).
  static StatusOr<std::unique_ptr<LibraryApi>> open(const std::string& db_path, const std::string& table,
                                                    const std::string& compare_path = "");

  // Every call but error takes `source=self|compare` (default self): the library it reads.
  // GET /api/clips[?q=TEXT][&limit=N]: the clips (name, header facts, user columns) by
  // name; q keeps those whose name or a user column contains TEXT (case-insensitive).
  ApiResponse clips(const ApiParams& p);
  // GET /api/clip?name=N: one clip's header facts, user columns, skeleton and preview level.
  ApiResponse clip(const ApiParams& p);
  // GET /api/positions?name=N[&level=L][&from=A][&to=B]: world positions of every node
  // for the frames k x 2^L in A..B, float32 little endian, frame-major (x, y, z).
  ApiResponse positions(const ApiParams& p);
  // GET /api/positions also takes layer=Q: the quality layers 0..Q of a layered stream
  // (beyond the last: full quality), passed to motion_positions.
  // GET /api/thumbnail?name=N[&poses=K][&width=W][&height=H][&view=V][&layer=Q]: a PNG
  // filmstrip drawn from the clip's coarse preview.
  ApiResponse thumbnail(const ApiParams& p);
  // GET /api/error?name=N[&with=M][&source=S]: the side-by-side mode's per-frame position
  // error of clip N (this library, full quality) against clip M (default N) of library S
  // (default: compare when there is one, else self), as JSON (serve_compare.cc).
  ApiResponse error(const ApiParams& p);
  // Content search (serve_search.cc), through the SQL functions of docs/sql.md:
  // GET /api/search?joint=J[&x0=..][&x1=..][&y0=..][&y1=..][&z0=..][&z1=..][&frame0=A][&frame1=B]
  // [&name=N][&limit=L]: the rows of motion_search(table, J) inside the box (bounds
  // inclusive, each optional), in its order (clip rowid, frame), at most L.
  ApiResponse search(const ApiParams& p);
  // GET /api/nearest?name=N&frame=F[&k=K][&exclude=clip|W]: motion_nearest(table, N, F, K,
  // exclude), nearest first.
  ApiResponse nearest(const ApiParams& p);

 private:
  // One library: its connection, the user columns of its table and a label for the page.
  struct Library {
    std::unique_ptr<LibraryDb> db;
    std::vector<std::string> user_columns;
    std::string label;
  };
  static StatusOr<Library> open_library(const std::string& path, const std::string& table);
  LibraryApi(Library self, Library compare, std::string table)
      : self_(std::move(self)), compare_(std::move(compare)), table_(std::move(table)) {}
  struct Facts;
  // The library the `source` parameter names (`fallback` when absent); false with a 400 otherwise.
  bool source(const ApiParams& p, const char* fallback, Library** out, ApiResponse* error);
  bool find(Library& lib, const std::string& name, Facts* out, ApiResponse* error);
  // The clip's frame count; false with a 404 (or 500) when there is no such clip.
  bool frame_count(Library& lib, const std::string& name, int* frames, ApiResponse* error);
  // The stream to decode the clip from at `level` and quality layers 0..`layer`: the `clip`
  // column at level `level` for progressive codecs (only those chunks are read: a preview
  // copies them), at level 0 (the stored stream) for the others (their previews are decoded
  // and encoded again, slowly); *left is the level still to apply when decoding it.
  bool read_for_level(Library& lib, const Facts& facts, int level, int layer, std::string* stream, int* left,
                      ApiResponse* error);
  // The clip's stream at `level` with quality layers 0..`layer` (kFullQuality: all), as `clip` reads it.
  bool read_clip(Library& lib, const std::string& name, int level, int layer, std::string* stream, ApiResponse* error);

  std::mutex mutex_;  // one request at a time (both connections)
  // Filmstrips drawn so far, by clip name, content hash and options (at most kMaxCachedThumbnails).
  std::mutex cache_mutex_;
  std::map<std::string, std::string> thumbnails_;
  Library self_;
  Library compare_;  // compare_.db is null without --compare
  std::string table_;
};

}  // namespace motion::cli
