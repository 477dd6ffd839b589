// Internal to motion_nearest (tvf_nearest.cc): one call's arguments checked
// and its rows found by a scan of every stored frame's features (exact: the
// k smallest squared distances, ties by name then frame).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "nearest_cache.h"

namespace motion::sql::nearest {

inline constexpr int kDefaultK = 10;
inline constexpr int kMaxK = 1000;

struct Hit {
  std::int32_t squared = 0;
  std::size_t clip = 0;  // index into LibraryFeatures::clips
  int frame = 0;
  bool operator<(const Hit& o) const {
    if (squared != o.squared) return squared < o.squared;
    if (clip != o.clip) return clip < o.clip;
    return frame < o.frame;
  }
};

struct Result {
  std::shared_ptr<const LibraryFeatures> features;
  std::vector<Hit> hits;  // nearest first
};

// What to leave out: nothing, the query's own clip, or its frames within `window` of the query frame.
struct Exclusion {
  bool clip = false;
  int window = -1;
};

// motion_nearest(library, clip, frame, k, exclude) (NULL k: kDefaultK; NULL exclude: nothing).
StatusOr<Result> nearest(sqlite3* db, Cache* cache, sqlite3_value* library, sqlite3_value* clip, sqlite3_value* frame,
                         sqlite3_value* k, sqlite3_value* exclude);

// The k nearest of `query` (kLanes values) among the frames of `f`, leaving
// out clip `own`'s frames by `ex` (own: an index into f.clips, or -1).
std::vector<Hit> scan(const LibraryFeatures& f, const std::int16_t* query, int k, std::ptrdiff_t own, int own_frame,
                      const Exclusion& ex);

}  // namespace motion::sql::nearest
