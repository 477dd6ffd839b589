// The motion_library virtual table's layout (docs/library.md): its arguments,
// its columns, its shadow tables and the keys of their rows. No SQLite calls
// here: only names, SQL text and numbers, so the layout reads in one place.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motion/codec.h"
#include "motion/status.h"

namespace motion::sql::library {

// A column the user declared besides `name`: stored as is in <table>_clip.
struct UserColumn {
  std::string name;  // unquoted
  std::string type;  // "TEXT", "INTEGER", "" (none)
};

// What CREATE VIRTUAL TABLE ... USING motion_library(...) said.
struct TableSpec {
  std::vector<UserColumn> columns;  // in declaration order, `name` not included
  EncodeOptions options;            // how BVH text inserted through SQL is encoded
};

// Parses the module arguments (argv[3..] of xCreate/xConnect): column
// definitions "name TYPE", and options='<JSON>' (the encode options of
// motion_encode, motion/encode_options_json.h). Fails with kInvalidArgument naming the argument.
StatusOr<TableSpec> parse_table_arguments(const std::vector<std::string>& args);

// The columns after `name` and the user columns, in this order (all HIDDEN).
enum class Hidden : int {
  kMotion = 0,  // the whole stream; the value an INSERT stores (BVH text or stream BLOB)
  kClip,        // the stream of frames from_frame..to_frame at `level`
  kBvh,         // the same as BVH text
  kTrajectory,  // JSON [[x,y,z],...] of `joint` over from_frame..to_frame
  kLevel,       // parameter: wavelet level (0 = full rate)
  kFromFrame,   // parameter: first frame (0-based)
  kToFrame,     // parameter: last frame (inclusive)
  kJoint,       // parameter: joint name or node index
  kFrames,      // read-only, from the stream
  kFrameTime,
  kCodec,
  kMode,
  kLevels,
  kBytes,
  kHash,   // content hash (library_hash.h); may be given on INSERT
  kLayer,  // parameter: quality layer of a layered stream (none given: full quality)
  kCount
};
const char* hidden_column_name(Hidden h);

// The statement for sqlite3_declare_vtab: the columns above, then, unless a
// user column has the table's name, the command column (HIDDEN, named as the
// table: INSERT INTO T(T) VALUES('rebuild'), FTS5's style; has_command_column).
std::string declare_vtab_sql(const TableSpec& spec, const std::string& table);
bool has_command_column(const TableSpec& spec, const std::string& table);
// CREATE TABLE statements of the shadow tables <table>_clip (with the digest
// column, library_binding.h), <table>_chunk, <table>_model (library_models.h)
// and the index tables (library_boxes.h, library_poses.h).
std::string create_shadow_tables_sql(const std::string& schema, const std::string& table, const TableSpec& spec);
// True for the suffixes of the shadow tables ("clip", "chunk", "model", "bbox", "boxclip", "skeleton", "pose").
bool is_shadow_suffix(const char* suffix);

// "x" with inner quotes doubled, in double quotes.
std::string quote_identifier(const std::string& name);
// "schema"."table_suffix"
std::string shadow_table(const std::string& schema, const std::string& table, const char* suffix);

// Keys of <table>_chunk rows: slot in bits 58..62 (0: stream headers; 1: chunk
// heads, the leading bytes of a chunk that a trajectory of a tip reads, see
// chunk_head_sizes; 31 - level: chunks of that level, less their heads, so the
// coarsest level comes first), clip id (1 .. 2^32-1) in bits 26..57, the
// chunk's index in its stream in bits 0..25. Slot first: the headers of all
// clips lie together, then the heads, then each level's chunks of all clips,
// so a preview of every clip reads one run of pages per level and never the
// pages of the finer levels, and a trajectory reads the heads' pages alone.
inline constexpr std::int64_t kMaxClipId = (std::int64_t{1} << 32) - 1;
inline constexpr int kMaxChunkLevel = 29;
inline constexpr int kHeadSlot = 1;
inline constexpr int kSlots = 32;
inline constexpr std::int64_t kMaxChunks = std::int64_t{1} << 26;
inline constexpr std::int64_t row_key(int slot, std::int64_t clip, std::int64_t index) {
  return (std::int64_t{slot} << 58) | (clip << 26) | index;
}
inline constexpr std::int64_t header_key(std::int64_t clip) { return row_key(0, clip, 0); }
inline constexpr std::int64_t chunk_key(std::int64_t clip, int level, std::int64_t index) {
  return row_key(31 - level, clip, index);
}
inline constexpr std::int64_t head_key(std::int64_t clip, std::int64_t index) {
  return row_key(kHeadSlot, clip, index);
}
// The keys of one clip in one slot: [row_key(slot, clip, 0), slot_last_key(slot, clip)].
inline constexpr std::int64_t slot_last_key(int slot, std::int64_t clip) { return row_key(slot, clip, kMaxChunks - 1); }
// The key offset that moves a row from clip `from` to clip `to` within its slot.
inline constexpr std::int64_t clip_key_delta(std::int64_t from, std::int64_t to) { return (to - from) << 26; }

}  // namespace motion::sql::library
