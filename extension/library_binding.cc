#include "library_binding.h"

#include <cstdio>
#include <cstring>
#include <utility>

#include "shared/library_hash.h"

namespace motion::sql::library {
namespace {

constexpr std::size_t kHashBytes = 8;

const char* type_name(int type) {
  switch (type) {
    case SQLITE_INTEGER: return "INTEGER";
    case SQLITE_FLOAT: return "REAL";
    case SQLITE_TEXT: return "TEXT";
    case SQLITE_BLOB: return "BLOB";
    default: return "NULL";
  }
}

void put_hash(std::uint64_t h, std::vector<std::uint8_t>* out) {
  for (std::size_t i = 0; i < kHashBytes; ++i) out->push_back(static_cast<std::uint8_t>(h >> (8 * i)));
}

bool hash_at(const std::vector<std::uint8_t>& digest, std::size_t slot, const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> h;
  put_hash(::motion::library::content_hash(data, size), &h);
  return std::memcmp(digest.data() + slot * kHashBytes, h.data(), kHashBytes) == 0;
}

// The digest's hashes for a stream: the header's, then one per chunk with a head.
std::size_t digest_hashes(const StreamInfo& info) {
  return 1 + (has_chunk_heads(info.codec, info.mode) ? info.chunks.size() : 0);
}

Status mismatch(const ClipBinding& b, const std::string& what) {
  return Status(ErrorCode::kCorrupt,
                b.what + ": " + what + ": the clip row and the stream rows do not belong together");
}

}  // namespace

ClipBinding read_binding(sqlite3_stmt* row, int first, bool has_digest, std::string what) {
  ClipBinding b;
  b.what = std::move(what);
  const char* const names[] = {"frames", "frame_time", "codec", "mode", "levels", "bytes"};
  const int types[] = {SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_TEXT, SQLITE_INTEGER, SQLITE_INTEGER};
  for (int i = 0; i < 6; ++i) {
    const int type = sqlite3_column_type(row, first + i);
    if (type != types[i] && b.bad_fact.empty()) {
      const unsigned char* text = sqlite3_column_text(row, first + i);
      b.bad_fact = std::string(names[i]) + " is " + type_name(type) + " '" +
                   (text ? reinterpret_cast<const char*>(text) : "") + "'";
    }
  }
  b.frames = sqlite3_column_int64(row, first);
  b.frame_time = sqlite3_column_double(row, first + 1);
  const unsigned char* codec = sqlite3_column_text(row, first + 2);
  b.codec = codec ? reinterpret_cast<const char*>(codec) : "";
  const unsigned char* mode = sqlite3_column_text(row, first + 3);
  b.mode = mode ? reinterpret_cast<const char*>(mode) : "";
  b.levels = sqlite3_column_int64(row, first + 4);
  b.bytes = sqlite3_column_int64(row, first + 5);
  if (has_digest) {
    const auto* d = static_cast<const std::uint8_t*>(sqlite3_column_blob(row, first + 6));
    const auto n = static_cast<std::size_t>(sqlite3_column_bytes(row, first + 6));
    b.digest = sqlite3_column_type(row, first + 6) == SQLITE_BLOB && n > 0 ? std::vector<std::uint8_t>(d, d + n)
                                                                           : std::vector<std::uint8_t>();
  }
  return b;
}

std::vector<std::uint8_t> stream_digest(const std::vector<std::uint8_t>& stream, const StreamInfo& info,
                                        const std::vector<std::size_t>& heads) {
  std::vector<std::uint8_t> out;
  put_hash(::motion::library::content_hash(stream.data(), info.header_bytes), &out);
  if (digest_hashes(info) == 1) return out;
  for (std::size_t i = 0; i < info.chunks.size(); ++i) {
    put_hash(::motion::library::content_hash(stream.data() + info.chunks[i].offset, heads[i]), &out);
  }
  return out;
}

Status check_header(const ClipBinding& b, const StreamInfo& info, const std::uint8_t* header, std::size_t size) {
  if (!b.bad_fact.empty()) return mismatch(b, "the clip row's " + b.bad_fact);
  const auto fact = [&](const char* name, const std::string& row, const std::string& stream) {
    return mismatch(b, std::string("the clip row's ") + name + " is " + row + ", its stream header's " + stream);
  };
  if (b.frames != info.frames) return fact("frames", std::to_string(b.frames), std::to_string(info.frames));
  if (b.frame_time != info.frame_time) {
    char row[32];
    char stream[32];
    std::snprintf(row, sizeof row, "%.17g", b.frame_time);
    std::snprintf(stream, sizeof stream, "%.17g", info.frame_time);
    return fact("frame_time", row, stream);
  }
  if (b.codec != codec_name(info.codec)) return fact("codec", "'" + b.codec + "'", codec_name(info.codec));
  if (b.mode != mode_name(info.mode)) return fact("mode", "'" + b.mode + "'", mode_name(info.mode));
  if (b.levels != info.levels) return fact("levels", std::to_string(b.levels), std::to_string(info.levels));
  if (b.bytes < 0 || static_cast<std::uint64_t>(b.bytes) != info.bytes) {
    return fact("bytes", std::to_string(b.bytes), std::to_string(info.bytes));
  }
  if (!b.digest) return Status();
  const std::size_t expected = digest_hashes(info) * kHashBytes;
  if (b.digest->size() != expected) {
    return mismatch(b, "the clip row's digest is " + std::to_string(b.digest->size()) + " bytes, its stream's " +
                           std::to_string(expected));
  }
  if (!hash_at(*b.digest, 0, header, size)) {
    return mismatch(b, "stream offset 0: the stream header row is not the clip row's (digest)");
  }
  return Status();
}

Status check_head(const ClipBinding& b, std::size_t index, std::size_t offset, const std::uint8_t* head,
                  std::size_t size) {
  if (!b.digest) return Status();
  const std::string at = "stream offset " + std::to_string(offset) + ": chunk " + std::to_string(index) + " head: ";
  if ((index + 2) * kHashBytes > b.digest->size()) return mismatch(b, at + "the clip row's digest has no hash for it");
  if (!hash_at(*b.digest, index + 1, head, size)) return mismatch(b, at + "its row is not the clip row's (digest)");
  return Status();
}

StatusOr<bool> has_digest_column(sqlite3* db, const std::string& schema, const std::string& table) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, "SELECT count(*) FROM pragma_table_info(?1, ?2) WHERE name = 'digest'", -1, &s, nullptr) !=
      SQLITE_OK) {
    return Status(ErrorCode::kIo, sqlite3_errmsg(db));
  }
  const std::string clip_table = table + "_clip";
  sqlite3_bind_text(s, 1, clip_table.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s, 2, schema.c_str(), -1, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(s);
  const bool has = rc == SQLITE_ROW && sqlite3_column_int(s, 0) > 0;
  sqlite3_finalize(s);
  if (rc != SQLITE_ROW)
    return Status(ErrorCode::kIo, "reading the columns of " + clip_table + ": " + sqlite3_errmsg(db));
  return has;
}

}  // namespace motion::sql::library
