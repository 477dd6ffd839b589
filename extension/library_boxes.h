// The spatial summaries of a motion_library table (docs/library.md, "Spatial
// summaries"): per clip, per block of kBoxFrames frames and per node (joints
// and End Sites), the bounding box of the node's world positions as a reader
// decodes them (decode_trajectory's values), kept in three shadow tables:
//
//   <table>_bbox      R*Tree (SQLite's rtree module): id, x0, x1, y0, y1, z0, z1, f0, f1, n0, n1
//   <table>_boxclip   one row per indexed clip: its skeleton, frames, nodes, block length and header hash
//   <table>_skeleton  the node names of each distinct skeleton (the node a joint name means, per clip)
//
// A box's id packs clip (bits 31..62), block (bits 11..30) and node (bits 0..10).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motion/codec.h"
#include "sql_support.h"

namespace motion::sql::library {

// Frames per box (docs/results.md, "Spatial summaries": box count against selectivity).
inline constexpr int kBoxFrames = 32;
inline constexpr int kMaxBoxNodes = 1 << 11;
inline constexpr std::int64_t kMaxBoxBlocks = std::int64_t{1} << 20;

inline constexpr std::int64_t box_id(std::int64_t clip, std::int64_t block, std::int64_t node) {
  return (clip << 31) | (block << 11) | node;
}
inline constexpr std::int64_t box_clip(std::int64_t id) { return id >> 31; }
inline constexpr std::int64_t box_block(std::int64_t id) { return (id >> 11) & (kMaxBoxBlocks - 1); }
inline constexpr int box_node(std::int64_t id) { return static_cast<int>(id & (kMaxBoxNodes - 1)); }

struct Box {
  std::int64_t block = 0;
  int node = 0;
  double lo[3] = {0, 0, 0};
  double hi[3] = {0, 0, 0};
  int first = 0;  // frames first..last
  int last = 0;
};

// The bounding box of points p (frames first..first + p.size() - 1).
Box bound_points(const std::vector<Eigen::Vector3d>& p, std::size_t begin, std::size_t end, int first_frame);

// Whether a stored box (read back from the R*Tree, float precision) holds
// `actual` and is no larger than float rounding makes it.
bool box_holds(const Box& stored, const Box& actual);
bool box_tight(const Box& stored, const Box& actual);

// The boxes of a whole stream (`data`, all of it): for every node the
// positions decode_trajectory gives (the tips of lossy IKBP from the tip
// streams, the others by forward kinematics of the decoded clip).
StatusOr<std::vector<Box>> stream_boxes(const std::uint8_t* data, std::size_t size, const StreamInfo& info);

// The node names of a skeleton as stored in <table>_skeleton.names (each
// name's length in 4 bytes little-endian, then its bytes), and back.
std::vector<std::uint8_t> pack_names(const Skeleton& sk);
std::vector<std::string> unpack_names(const void* data, std::size_t size);

// The hash of a stream's header bytes kept in <table>_boxclip.header.
std::int64_t header_hash(const std::uint8_t* data, const StreamInfo& info);

// The index tables of one motion_library table.
class BoxIndex {
 public:
  BoxIndex(sqlite3* db, std::string schema, std::string table)
      : db_(db), schema_(std::move(schema)), table_(std::move(table)) {}

  // How many of the three index tables exist (3: indexed; 0: a table made
  // before them, answered by brute force; else damaged).
  StatusOr<int> tables_present() const;
  // Whether the table is indexed; an error for a partial set of index tables.
  StatusOr<bool> present() const;
  // (Re)creates the three tables, empty.
  Status create() const;
  // Drops them (DROP TABLE of the library, a rebuild).
  Status drop() const;
  Status rename(const std::string& to) const;

  // Adds the boxes of clip `clip` (whole stream `data`).
  Status add(std::int64_t clip, const std::uint8_t* data, std::size_t size, const StreamInfo& info) const;
  // Removes the clip's boxes (nothing when it has none).
  Status remove(std::int64_t clip) const;
  // Moves the clip's boxes to another clip id (a rowid change).
  Status move(std::int64_t from, std::int64_t to) const;

  std::string table(const char* suffix) const;

  // The box grid of an indexed clip (0 x 0 when it has no index row).
  struct Shape {
    std::int64_t blocks = 0;
    std::int64_t nodes = 0;
  };
  StatusOr<Shape> shape_of(std::int64_t clip) const;

 private:
  Status exec(const std::string& sql) const;
  StatusOr<std::int64_t> skeleton_id(const Skeleton& sk) const;
  // Runs box_sql (?1: a box id of clip `from`, ?2: the same box's id under
  // clip `to`, when it has a ?2) for every box of `from`, then clip_sql (?1
  // from, ?2 to) on its <table>_boxclip row.
  Status each_box(std::int64_t from, std::int64_t to, const std::string& box_sql, const std::string& clip_sql,
                  const char* what) const;

  sqlite3* db_;
  std::string schema_;
  std::string table_;
};

// "CREATE VIRTUAL TABLE ... USING rtree(...); CREATE TABLE ..." of the three tables.
std::string create_box_tables_sql(const std::string& schema, const std::string& table);

}  // namespace motion::sql::library
