// Internal to motion_nearest (tvf_nearest.cc): the pose features of every
// frame of a motion_library table in memory, expanded (pose_feature.h:
// kLanes int16 per frame), clips in name order, kept per connection and
// made again when the database may have changed (docs/sql.md, "motion_nearest").
//
// Loaded from <table>_pose, each row checked against its clip: its digest,
// its header hash against the clip's stream header row, one row per clip.
// A table without <table>_pose (made before it) is loaded by decoding every
// clip (`motion` through the table itself) and computing the features: the
// same values, by brute force.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "pose_feature.h"
#include "sql_support.h"

namespace motion::sql::nearest {

struct ClipFeatures {
  std::int64_t id = 0;
  std::string name;
  int frames = 0;
  std::size_t first = 0;  // its first frame's index in LibraryFeatures::lanes / kLanes
  bool has = false;       // false: its skeleton has no head, two hands and two feet
};

struct LibraryFeatures {
  std::string table;
  std::vector<ClipFeatures> clips;  // by name
  std::vector<std::int16_t> lanes;  // total frames x kLanes
  std::unordered_map<std::string, std::size_t> by_name;
  bool from_rows = false;  // read from <table>_pose (else computed from the streams)
};

// What tells a connection's cached features from the database's current ones.
struct Version {
  std::string table;
  unsigned int data_version = 0;  // SQLITE_FCNTL_DATA_VERSION of main: any commit, this connection's too
  std::int64_t changes = 0;       // sqlite3_total_changes64: writes not committed yet
  int schema = 0;                 // PRAGMA schema_version
  bool operator==(const Version& o) const {
    return table == o.table && data_version == o.data_version && changes == o.changes && schema == o.schema;
  }
};

class Cache {
 public:
  // The features of `table` (a motion_library table in main), loaded unless
  // the cached ones are current. Inside an explicit transaction nothing is
  // kept for later statements (a ROLLBACK would not be seen).
  StatusOr<std::shared_ptr<const LibraryFeatures>> get(sqlite3* db, const std::string& table);

 private:
  std::shared_ptr<const LibraryFeatures> kept_;
  Version version_;
};

// Loads them (Cache::get's work).
StatusOr<std::shared_ptr<const LibraryFeatures>> load_features(sqlite3* db, const std::string& table);

}  // namespace motion::sql::nearest
