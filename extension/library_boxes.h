// The spatial summaries of a motion_library table (docs/library.md, "Spatial
// summaries"): per clip and per block of kBoxFrames frames, the bounding box
// of the whole body's world positions as a reader decodes them
// (decode_trajectory's values), and beside it each node's box (joints and End
// Sites) quantised inside the body box, rounded outward. Three shadow tables:
//
//   <table>_bbox      R*Tree (SQLite's rtree module): id, x0, x1, y0, y1, z0, z1, +nodes
//                     (the body box, float-exact; nodes: the quantised node boxes, node_box)
//   <table>_boxclip   one row per indexed clip: its skeleton, frames, nodes, block length,
//                     bits per bound and header hash
//   <table>_skeleton  the node names of each distinct skeleton (the node a joint name means, per clip)
//
// A box's id packs clip (bits 20..62) and block (bits 0..19).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motion/codec.h"
#include "sql_support.h"

namespace motion::sql::library {

// Frames per block and bits per quantised bound (docs/results.md, "Content
// queries": index bytes against the blocks a selective query decodes).
inline constexpr int kBoxFrames = 128;
inline constexpr int kBoundBits = 8;
inline constexpr int kMaxBoxNodes = 1 << 15;
inline constexpr std::int64_t kMaxBoxBlocks = std::int64_t{1} << 20;

inline constexpr std::int64_t box_id(std::int64_t clip, std::int64_t block) { return (clip << 20) | block; }
inline constexpr std::int64_t box_clip(std::int64_t id) { return id >> 20; }
inline constexpr std::int64_t box_block(std::int64_t id) { return id & (kMaxBoxBlocks - 1); }

struct Box {
  double lo[3] = {0, 0, 0};
  double hi[3] = {0, 0, 0};
  int first = 0;  // frames first..last
  int last = 0;
};

// One row of <table>_bbox: a block of a clip.
struct BlockBoxes {
  std::int64_t block = 0;
  Box body;                         // bounds exactly representable as floats (the R*Tree keeps them exactly)
  std::vector<std::uint8_t> nodes;  // node_box's bytes
};

// The bytes of the quantised boxes of `nodes` nodes at `bits` (4 or 8) per bound.
std::size_t node_bytes(std::int64_t nodes, int bits);
// Node `node`'s box within block box `body` from the block's node bytes
// (node_bytes(nodes, bits) of them: the caller checks the size). It holds
// every position of the node that the body box's quantisation was made from.
Box node_box(const Box& body, const std::uint8_t* nodes, int node, int bits);

// The bounding box of points p (frames first..first + p.size() - 1).
Box bound_points(const std::vector<Eigen::Vector3d>& p, std::size_t begin, std::size_t end, int first_frame);

// Whether box `outer` holds box `inner` (bounds and frames).
bool box_holds(const Box& outer, const Box& inner);

// The blocks of a whole stream (`data`, all of it), from every node's
// positions as decode_trajectory gives them (the tips of lossy IKBP from the
// tip streams, the others by forward kinematics of the decoded clip).
// `decoded`, when given, is decode_stream of `data` (so it is not decoded again).
StatusOr<std::vector<BlockBoxes>> stream_blocks(const std::uint8_t* data, std::size_t size, const StreamInfo& info,
                                                const Clip* decoded = nullptr);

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

  // Adds the boxes of clip `clip` (whole stream `data`; `decoded`: its decode_stream, when the caller has it).
  Status add(std::int64_t clip, const std::uint8_t* data, std::size_t size, const StreamInfo& info,
             const Clip* decoded = nullptr) const;
  // Removes the clip's boxes (nothing when it has none).
  Status remove(std::int64_t clip) const;
  // Moves the clip's boxes to another clip id (a rowid change).
  Status move(std::int64_t from, std::int64_t to) const;

  std::string table(const char* suffix) const;

  // Makes the R*Tree close the blob handle it keeps open on its node table for the
  // rest of a write transaction (SQLite 3.40's rtree): an open handle counts as a
  // running statement, so a sqlite3_interrupt would stay in force, failing every later
  // statement of the connection, COMMIT and ROLLBACK too (tests/sql/interrupt_test.py).
  // add, remove and move call it after their writes.
  Status release_rtree() const;

  // The blocks of an indexed clip (0 when it has no index row).
  StatusOr<std::int64_t> blocks_of(std::int64_t clip) const;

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
