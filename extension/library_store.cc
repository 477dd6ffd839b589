#include "library_store.h"

#include <cstring>
#include <utility>

#include "library_schema.h"

namespace motion::sql::library {
namespace {

enum Statement { kRead = 0, kInsert, kDelete, kMove, kStatements };

// SQLite refuses BLOBs above 1e9 bytes by default; a header claiming more is corrupt.
constexpr std::size_t kMaxStreamBytes = std::size_t{1} << 31;

}  // namespace

std::vector<int> all_chunks(const StreamInfo& info) {
  std::vector<int> all(info.chunks.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  return all;
}

ClipStore::ClipStore(sqlite3* db, std::string schema, std::string table)
    : db_(db), stmts_(db, schema, table, "chunk", kStatements), models_(db, schema, table) {}

ClipStore::~ClipStore() { close(); }

void ClipStore::close() {
  stmts_.close();
  models_.close();
}

void ClipStore::rename(std::string table) {
  models_.rename(table);  // each closes its statements first
  stmts_.rename(std::move(table));
}

Status ClipStore::sqlite_error(const std::string& what) const { return stmts_.error(what); }

StatusOr<sqlite3_stmt*> ClipStore::statement(int which, const char* sql_format) {
  return stmts_.get(which, sql_format);
}

Status ClipStore::join_shared_header(const std::uint8_t* row, std::size_t size, const ModelReference& ref,
                                     const std::string& what, std::vector<std::uint8_t>* header, std::size_t* fetched) {
  MOTION_ASSIGN_OR_RETURN(const std::vector<std::uint8_t>* section, models_.section(ref.model, what, fetched));
  const std::uint8_t* rest = row + kModelPreface;
  header->clear();
  header->reserve(size - kModelPreface + section->size());
  header->insert(header->end(), rest, rest + ref.offset);
  header->insert(header->end(), section->begin(), section->end());
  header->insert(header->end(), rest + ref.offset, row + size);
  return Status();
}

StatusOr<PartialStream> ClipStore::read_header(std::int64_t clip, ClipBinding binding) {
  const std::string& what = binding.what;
  MOTION_ASSIGN_OR_RETURN(sqlite3_stmt * s, statement(kRead, "SELECT data FROM %T WHERE id = ?1"));
  sqlite3_bind_int64(s, 1, header_key(clip));
  const int rc = sqlite3_step(s);
  if (rc == SQLITE_DONE) return Status(ErrorCode::kCorrupt, what + ": the stream header row is missing");
  if (rc != SQLITE_ROW) return sqlite_error(what + ": reading the stream header");
  const auto* row = static_cast<const std::uint8_t*>(sqlite3_column_blob(s, 0));
  const std::size_t row_size = static_cast<std::size_t>(sqlite3_column_bytes(s, 0));
  MOTION_ASSIGN_OR_RETURN(const bool shared, models_.present());
  std::vector<std::uint8_t> joined;
  std::size_t fetched = 0;
  ModelReference ref;
  if (shared) {
    MOTION_ASSIGN_OR_RETURN(ref, read_model_reference(row, row_size, what));
    MOTION_RETURN_IF_ERROR(join_shared_header(row, row_size, ref, what, &joined, &fetched));
  }
  const std::uint8_t* data = shared ? joined.data() : row;
  const std::size_t size = shared ? joined.size() : row_size;
  StatusOr<StreamInfo> info = read_stream_info(data, size);
  if (!info.ok()) return Status(info.status().code(), what + ": " + info.status().message());
  // The claimed stream size sizes the buffer: refuse what this connection could not hold as one value.
  const auto limit = static_cast<std::size_t>(sqlite3_limit(db_, SQLITE_LIMIT_LENGTH, -1));
  if (info->header_bytes == size && info->bytes > limit) {
    return Status(ErrorCode::kLimit, what + ": the stream is " + std::to_string(info->bytes) +
                                         " bytes, more than SQLITE_LIMIT_LENGTH (" + std::to_string(limit) + ")");
  }
  if (info->header_bytes != size || info->bytes > kMaxStreamBytes) {
    return Status(ErrorCode::kCorrupt, what + ": the stream header row is " + std::to_string(size) +
                                           " bytes, its header " + std::to_string(info->header_bytes) + " (stream " +
                                           std::to_string(info->bytes) + ")");
  }
  if (shared && (info->skeleton_offset != ref.offset || info->skeleton_bytes != size - (row_size - kModelPreface))) {
    return Status(ErrorCode::kCorrupt, what + ": the stream header row's skeleton reference does not fit its header");
  }
  MOTION_RETURN_IF_ERROR(check_header(binding, *info, data, size));
  PartialStream out;
  out.bytes.assign(info->bytes, 0);
  std::memcpy(out.bytes.data(), data, size);
  out.bytes_read = row_size + fetched;
  out.info = std::move(info).value();
  out.binding = std::move(binding);
  sqlite3_reset(s);
  return out;
}

// Copies row `key` into s->bytes at `offset`; the row must hold between 1 (or
// `min_size`) and `max_size` bytes. Returns its size, 0 when the row is missing.
StatusOr<std::size_t> ClipStore::fetch(std::int64_t key, std::size_t offset, std::size_t min_size, std::size_t max_size,
                                       PartialStream* out, const std::string& what) {
  MOTION_ASSIGN_OR_RETURN(sqlite3_stmt * s, statement(kRead, "SELECT data FROM %T WHERE id = ?1"));
  sqlite3_bind_int64(s, 1, key);
  const int rc = sqlite3_step(s);
  if (rc == SQLITE_DONE) return std::size_t{0};
  if (rc != SQLITE_ROW) return sqlite_error(what);
  const std::size_t size = static_cast<std::size_t>(sqlite3_column_bytes(s, 0));
  if (size < min_size || size > max_size) {
    return Status(ErrorCode::kCorrupt,
                  what + ": its row holds " + std::to_string(size) + " bytes, the index says " +
                      (min_size == max_size ? std::to_string(max_size)
                                            : std::to_string(min_size) + ".." + std::to_string(max_size)));
  }
  if (size > 0) std::memcpy(out->bytes.data() + offset, sqlite3_column_blob(s, 0), size);
  out->bytes_read += size;
  sqlite3_reset(s);
  return size;
}

Status ClipStore::read_chunks(std::int64_t clip, const std::vector<int>& chunks, PartialStream* out) {
  const std::string& what = out->binding.what;
  for (int i : chunks) {
    const ChunkInfo& c = out->info.chunks[static_cast<std::size_t>(i)];
    const std::string chunk = what + ": chunk " + std::to_string(i) + " (level " + std::to_string(c.level) + ")";
    // The level row holds the chunk less its head; the head row, in streams whose chunks have heads, the rest.
    std::size_t head = 0;
    if (has_chunk_heads(out->info.codec, out->info.mode)) {
      MOTION_ASSIGN_OR_RETURN(head, fetch(head_key(clip, i), c.offset, 1, c.size, out, chunk + " head"));
      if (head > 0) {
        MOTION_RETURN_IF_ERROR(
            check_head(out->binding, static_cast<std::size_t>(i), c.offset, out->bytes.data() + c.offset, head));
      }
    }
    MOTION_ASSIGN_OR_RETURN(std::size_t body, fetch(chunk_key(clip, c.level, i), c.offset + head, c.size - head,
                                                    c.size - head, out, chunk));
    if (head + body != c.size) return Status(ErrorCode::kCorrupt, chunk + ": its row is missing");
  }
  // Every chunk fetched is checked against its CRC here, before any reader
  // hands out its bytes (`motion`, a whole `clip`, a preview's copied bands).
  const Status crc = check_chunks(out->bytes.data(), out->bytes.size(), chunks);
  if (!crc.ok()) return Status(crc.code(), what + ": " + crc.message());
  return Status();
}

Status ClipStore::read_heads(std::int64_t clip, const std::vector<int>& chunks, PartialStream* out) {
  for (int i : chunks) {
    const ChunkInfo& c = out->info.chunks[static_cast<std::size_t>(i)];
    const std::string chunk = out->binding.what + ": chunk " + std::to_string(i) + " head";
    MOTION_ASSIGN_OR_RETURN(std::size_t head, fetch(head_key(clip, i), c.offset, 1, c.size, out, chunk));
    if (head == 0) return Status(ErrorCode::kCorrupt, chunk + ": its row is missing");
    MOTION_RETURN_IF_ERROR(
        check_head(out->binding, static_cast<std::size_t>(i), c.offset, out->bytes.data() + c.offset, head));
  }
  return Status();
}

Status ClipStore::write_stream(std::int64_t clip, const std::vector<std::uint8_t>& stream, const StreamInfo& info,
                               const std::vector<std::size_t>& heads) {
  if (clip < 1 || clip > kMaxClipId) {
    return Status(ErrorCode::kLimit,
                  "clip rowid " + std::to_string(clip) + " is outside 1.." + std::to_string(kMaxClipId));
  }
  if (info.chunks.size() >= static_cast<std::size_t>(kMaxChunks)) {
    return Status(ErrorCode::kLimit, "a stream of " + std::to_string(info.chunks.size()) +
                                         " chunks is more than this table stores (" + std::to_string(kMaxChunks - 1) +
                                         ")");
  }
  auto put = [&](std::int64_t key, std::size_t offset, std::size_t size) {
    return put_row(key, stream.data() + offset, size);
  };
  MOTION_ASSIGN_OR_RETURN(const bool shared, models_.present());
  if (shared) {
    MOTION_ASSIGN_OR_RETURN(const std::int64_t model,
                            models_.acquire(stream.data() + info.skeleton_offset, info.skeleton_bytes));
    const std::vector<std::uint8_t> row = shared_header_row(stream.data(), info, static_cast<std::uint32_t>(model));
    MOTION_RETURN_IF_ERROR(put_row(header_key(clip), row.data(), row.size()));
  } else {
    MOTION_RETURN_IF_ERROR(put(header_key(clip), 0, info.header_bytes));
  }
  for (std::size_t i = 0; i < info.chunks.size(); ++i) {
    const ChunkInfo& c = info.chunks[i];
    if (c.level > kMaxChunkLevel) {
      return Status(ErrorCode::kLimit,
                    "chunk level " + std::to_string(c.level) + " is above " + std::to_string(kMaxChunkLevel));
    }
    const std::size_t head = heads[i];
    const auto index = static_cast<std::int64_t>(i);
    if (head > 0) MOTION_RETURN_IF_ERROR(put(head_key(clip, index), c.offset, head));
    MOTION_RETURN_IF_ERROR(put(chunk_key(clip, c.level, index), c.offset + head, c.size - head));
  }
  return Status();
}

Status ClipStore::put_row(std::int64_t key, const std::uint8_t* data, std::size_t size) {
  MOTION_ASSIGN_OR_RETURN(sqlite3_stmt * s, statement(kInsert, "INSERT INTO %T(id, data) VALUES(?1, ?2)"));
  sqlite3_bind_int64(s, 1, key);
  sqlite3_bind_blob64(s, 2, data, size, SQLITE_STATIC);
  const int rc = sqlite3_step(s);
  sqlite3_reset(s);
  return rc == SQLITE_DONE ? Status() : sqlite_error("storing a chunk");
}

// Runs `which` (with ?1 .. ?2 the key range of a clip in a slot, ?3 bound by the caller) for every slot.
Status ClipStore::for_each_slot(int which, const char* sql, std::int64_t clip, std::int64_t delta, const char* what) {
  MOTION_ASSIGN_OR_RETURN(sqlite3_stmt * s, statement(which, sql));
  for (int slot = 0; slot < kSlots; ++slot) {
    sqlite3_reset(s);
    sqlite3_bind_int64(s, 1, row_key(slot, clip, 0));
    sqlite3_bind_int64(s, 2, slot_last_key(slot, clip));
    if (which == kMove) sqlite3_bind_int64(s, 3, delta);
    if (sqlite3_step(s) != SQLITE_DONE) return sqlite_error(what);
  }
  sqlite3_reset(s);
  return Status();
}

Status ClipStore::delete_stream(std::int64_t clip) {
  MOTION_ASSIGN_OR_RETURN(const bool shared, models_.present());
  if (shared) {
    // The clip's reference to its shared skeleton goes with its header row.
    MOTION_ASSIGN_OR_RETURN(sqlite3_stmt * s, statement(kRead, "SELECT data FROM %T WHERE id = ?1"));
    sqlite3_bind_int64(s, 1, header_key(clip));
    const int rc = sqlite3_step(s);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE) return sqlite_error("reading a clip's header row");
    if (rc == SQLITE_ROW) {
      const std::string what = "clip row " + std::to_string(clip);
      StatusOr<ModelReference> ref = read_model_reference(static_cast<const std::uint8_t*>(sqlite3_column_blob(s, 0)),
                                                          static_cast<std::size_t>(sqlite3_column_bytes(s, 0)), what);
      sqlite3_reset(s);
      // A damaged reference does not keep a clip from being deleted: its
      // skeleton row's count is then off, which 'integrity-check' reports and
      // 'rebuild' corrects (library_commands.cc).
      if (ref.ok()) {
        const Status released = models_.release(ref->model, what);
        if (!released.ok() && released.code() != ErrorCode::kCorrupt) return released;
      }
    }
    sqlite3_reset(s);
  }
  return for_each_slot(kDelete, "DELETE FROM %T WHERE id BETWEEN ?1 AND ?2", clip, 0, "deleting a clip's chunks");
}

Status ClipStore::move_stream(std::int64_t from, std::int64_t to) {
  if (to < 1 || to > kMaxClipId) {
    return Status(ErrorCode::kLimit,
                  "clip rowid " + std::to_string(to) + " is outside 1.." + std::to_string(kMaxClipId));
  }
  return for_each_slot(kMove, "UPDATE %T SET id = id + ?3 WHERE id BETWEEN ?1 AND ?2", from, clip_key_delta(from, to),
                       "moving a clip's chunks");
}

}  // namespace motion::sql::library
