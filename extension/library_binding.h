// Binding a motion_library clip row to its stream rows (docs/library.md,
// "What a read guarantees"): what the <table>_clip row says of its stream, and
// the checks every read makes of the rows it fetches from <table>_chunk, so
// that a clip never gives another clip's data (rows swapped, keys moved,
// facts edited by hand): the read fails instead.
//
// The clip row's facts (frames, frame_time, codec, mode, levels, bytes) must
// be the header's; its digest (tables made since issue 19: 8 bytes of FNV-1a
// 64 of the header row, then 8 per chunk head row, little-endian) must be that
// of the header row and of each head row read. The header holds every chunk's
// CRC, so the digest binds every chunk row too. Tables made before the digest
// have no such column: their reads check the facts alone.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "motion/codec.h"
#include "sql_support.h"

namespace motion::sql::library {

// What a clip row says of its stream.
struct ClipBinding {
  std::string what;  // "clip 'walk'", for errors
  sqlite3_int64 frames = 0;
  double frame_time = 0.0;
  std::string codec;
  std::string mode;
  sqlite3_int64 levels = 0;
  sqlite3_int64 bytes = 0;
  std::string bad_fact;                             // a fact of the wrong type ("frames is REAL 40.5"), else ""
  std::optional<std::vector<std::uint8_t>> digest;  // nullopt: a table made before the digest
};

// The binding of the current row of `row`, whose columns first .. first + 5
// are frames .. bytes and first + 6 the digest (ignored when !has_digest).
ClipBinding read_binding(sqlite3_stmt* row, int first, bool has_digest, std::string what);

// The digest of `stream` (checked by read_stream_info as `info`), whose chunk
// heads are `heads` bytes (chunk_head_sizes; 0 where a chunk has none).
std::vector<std::uint8_t> stream_digest(const std::vector<std::uint8_t>& stream, const StreamInfo& info,
                                        const std::vector<std::size_t>& heads);

// Checks a header row (`size` bytes, parsed as `info`) against the clip row.
Status check_header(const ClipBinding& b, const StreamInfo& info, const std::uint8_t* header, std::size_t size);

// Checks the head row of chunk `index` (at stream offset `offset`) against the clip row's digest.
Status check_head(const ClipBinding& b, std::size_t index, std::size_t offset, const std::uint8_t* head,
                  std::size_t size);

// Whether <table>_clip of `schema` has the digest column.
StatusOr<bool> has_digest_column(sqlite3* db, const std::string& schema, const std::string& table);

}  // namespace motion::sql::library
