// The pose features of a motion_library table (docs/library.md, "Pose
// features"; the feature: docs/pose.md, pose_feature.h), one row per clip in
//
//   <table>_pose(clip INTEGER PRIMARY KEY, frames, frame_time, header, digest, data BLOB)
//
// `data` is pack_features' BLOB (NULL for a clip whose skeleton has no head,
// two hands and two feet), `header` FNV-1a 64 of the clip's stream header
// row (it ties the row to the stream), `digest` FNV-1a 64 of `data`.
// Kept in step by the table's writes, made again by 'rebuild', checked by
// 'integrity-check'; motion_nearest reads it (nearest_cache.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motion/codec.h"
#include "sql_support.h"

namespace motion::sql::library {

std::string create_pose_table_sql(const std::string& schema, const std::string& table);

class PoseIndex {
 public:
  PoseIndex(sqlite3* db, std::string schema, std::string table)
      : db_(db), schema_(std::move(schema)), table_(std::move(table)) {}

  // Whether <table>_pose exists (tables made before it have none: motion_nearest decodes every clip).
  StatusOr<bool> present() const;
  // Makes it empty: DELETE when it exists (a DROP fails inside the table's own INSERT), else CREATE.
  Status reset() const;
  Status drop() const;
  Status rename(const std::string& to) const;

  // The write hooks; each does nothing when the table has no <table>_pose.
  // A new clip's row (whole stream `data`; `decoded`: its decode_stream, when the caller has it).
  Status add(std::int64_t clip, const std::uint8_t* data, std::size_t size, const StreamInfo& info,
             const Clip* decoded = nullptr) const;
  // UPDATE: a rowid change moves the row; a new stream (data != nullptr) replaces it.
  Status update(std::int64_t old_id, std::int64_t new_id, const std::uint8_t* data, std::size_t size,
                const StreamInfo* info) const;
  Status remove(std::int64_t clip) const;

  // "" when the clip's row is what its stream makes, else what differs.
  StatusOr<std::string> check(std::int64_t clip, const std::uint8_t* data, std::size_t size,
                              const StreamInfo& info) const;
  StatusOr<std::int64_t> rows() const;

  std::string table() const;

 private:
  Status exec(const std::string& sql) const;
  // The row's values for a stream: frames, frame_time, header hash, data (empty: NULL).
  struct Row {
    std::int64_t frames = 0;
    double frame_time = 0;
    std::int64_t header = 0;
    std::vector<std::uint8_t> data;
    bool has_data = false;
  };
  static StatusOr<Row> row_of(const std::uint8_t* data, std::size_t size, const StreamInfo& info,
                              const Clip* decoded = nullptr);
  // check() of a row whose BLOB has version 1 (`s` at the row: frames, frame_time, header, digest, data).
  static std::string check_version_1(sqlite3_stmt* s, const Row& want);

  sqlite3* db_;
  std::string schema_;
  std::string table_;
};

}  // namespace motion::sql::library
