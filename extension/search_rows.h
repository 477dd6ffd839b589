// Internal to motion_search (search_vtab.cc): the rows of one call, found
// through the library's spatial index (library_boxes.h) when it has one,
// by decoding every clip otherwise (a table made before the index).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "library_boxes.h"
#include "library_store.h"
#include "search_plan.h"

namespace motion::sql::search {

struct Row {
  std::int64_t clip;
  int name;  // index into SearchResult::names
  int frame;
  Eigen::Vector3d p;
};

struct SearchResult {
  std::vector<std::string> names;
  std::vector<Row> rows;  // by clip id, then frame
};

// What a cursor keeps between calls (the inner side of a join calls it once per
// outer row): its statements, prepared once, and what it decoded.
struct SearchCache {
  SearchCache() = default;
  SearchCache(const SearchCache&) = delete;
  SearchCache& operator=(const SearchCache&) = delete;
  ~SearchCache();
  // Of the table last searched (`table`): its statements by SQL, its stream reader and whether it is indexed.
  std::string table;
  std::map<std::string, sqlite3_stmt*> statements;
  std::unique_ptr<library::ClipStore> store;
  std::optional<bool> indexed;
  std::map<std::tuple<std::int64_t, int, std::int64_t>, std::vector<Eigen::Vector3d>> blocks;
  std::map<std::int64_t, std::string> names;  // clip id -> name, of the clips whose header was read
  std::optional<bool> digest;                 // whether <table>_clip has the digest column
  std::int64_t blocks_decoded = 0;            // blocks decoded by this cursor, all calls
};

// The rows of motion_search(library, joint) within `bounds`. `library` and
// `joint` are the call's arguments (checked here: errors name them).
StatusOr<SearchResult> search(sqlite3* db, sqlite3_value* library, sqlite3_value* joint, const Bounds& bounds,
                              SearchCache* cache);

}  // namespace motion::sql::search
