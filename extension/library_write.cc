// motion_library's write path: xUpdate inserts, updates and deletes clips,
// keeping <table>_clip (name, user columns, hash, stream facts) and the
// stream's rows in <table>_chunk (ClipStore) in step. Everything an INSERT or
// UPDATE may be refused for is checked before its first write.
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "library_vtab.h"
#include "motion/bvh.h"
#include "shared/library_hash.h"

namespace motion::sql::library {
namespace {

std::string value_text(sqlite3_value* v) {
  const unsigned char* s = sqlite3_value_text(v);
  return s ? reinterpret_cast<const char*>(s) : "";
}

// A clip's stream from the value an INSERT or UPDATE gives `motion`: a stream
// BLOB (checked: header, size, and a full decode, which verifies every chunk's
// checksum) or BVH text (parsed, and encoded with the table's options).
struct NewStream {
  std::vector<std::uint8_t> bytes;
  StreamInfo info;
  std::vector<std::size_t> heads;    // chunk_head_sizes
  std::vector<std::uint8_t> digest;  // of its rows (library_binding.h)
  std::int64_t hash = 0;             // of the value's bytes
  std::optional<Clip> decoded;       // decode_stream of bytes, when the check made it (the indexes reuse it)
};

StatusOr<NewStream> stream_from_value(const LibraryTable* t, sqlite3_value* v, const std::string& what) {
  const int type = sqlite3_value_type(v);
  if (type != SQLITE_BLOB && type != SQLITE_TEXT) {
    return Status(ErrorCode::kInvalidArgument, what + ": motion takes BVH text or a motion stream BLOB");
  }
  const auto* data =
      static_cast<const std::uint8_t*>(type == SQLITE_BLOB ? sqlite3_value_blob(v) : sqlite3_value_text(v));
  const std::size_t size = static_cast<std::size_t>(sqlite3_value_bytes(v));
  const bool is_stream = type == SQLITE_BLOB && size >= 4 && std::memcmp(data, kStreamMagic, 4) == 0;
  NewStream out;
  out.hash = ::motion::library::content_hash_sql(data, size);
  if (is_stream) {
    out.bytes.assign(data, data + size);
  } else {
    StatusOr<Clip> clip = parse_bvh(std::string_view(reinterpret_cast<const char*>(data), size), what);
    if (!clip.ok()) return clip.status();
    StatusOr<std::vector<std::uint8_t>> stream = encode_clip(*clip, t->spec.options);
    if (!stream.ok()) return Status(stream.status().code(), what + ": " + stream.status().message());
    out.bytes = std::move(stream).value();
  }
  StatusOr<StreamInfo> info = read_stream_info(out.bytes.data(), out.bytes.size());
  if (!info.ok()) return Status(info.status().code(), what + ": " + info.status().message());
  if (info->bytes != out.bytes.size()) {
    return Status(ErrorCode::kTruncated, what + ": the stream is " + std::to_string(out.bytes.size()) +
                                             " bytes, its header declares " + std::to_string(info->bytes));
  }
  if (is_stream) {
    // Every chunk's CRC (a decode reads only the chunks it needs), then the values.
    Status crc = check_chunks(out.bytes.data(), out.bytes.size(), all_chunks(*info));
    if (!crc.ok()) return Status(crc.code(), what + ": " + crc.message());
    StatusOr<Clip> check = decode_stream(out.bytes.data(), out.bytes.size());
    if (!check.ok()) return Status(check.status().code(), what + ": " + check.status().message());
    out.decoded = std::move(check).value();
  }
  out.info = std::move(info).value();
  StatusOr<std::vector<std::size_t>> heads = chunk_head_sizes(out.bytes.data(), out.bytes.size());
  if (!heads.ok()) return Status(heads.status().code(), what + ": " + heads.status().message());
  out.heads = std::move(heads).value();
  out.digest = stream_digest(out.bytes, out.info, out.heads);
  return out;
}

// Binds the stream facts of the <table>_clip columns hash..bytes at ?3..?9,
// and the digest at ?10 (the statement names it only in tables that have the column).
void bind_stream_facts(sqlite3_stmt* s, const NewStream& n, std::int64_t hash) {
  sqlite3_bind_int64(s, 3, hash);
  sqlite3_bind_int(s, 4, n.info.frames);
  sqlite3_bind_double(s, 5, n.info.frame_time);
  sqlite3_bind_text(s, 6, codec_name(n.info.codec), -1, SQLITE_STATIC);
  sqlite3_bind_text(s, 7, mode_name(n.info.mode), -1, SQLITE_STATIC);
  sqlite3_bind_int(s, 8, n.info.levels);
  sqlite3_bind_int64(s, 9, static_cast<sqlite3_int64>(n.info.bytes));
  sqlite3_bind_blob64(s, 10, n.digest.data(), n.digest.size(), SQLITE_STATIC);
}

// The first parameter of the user columns in the statements of <table>_clip (after id, name, the facts, the digest).
constexpr int kFirstUserParameter = 11;

// `s` with the clip's name in front of its message.
Status with_clip(const std::string& name, const Status& s) {
  return s.ok() ? s : Status(s.code(), "clip '" + name + "': " + s.message());
}

// Runs a prepared write on <table>_clip, turning a clash of names into a clear message.
Status step_clip_write(LibraryTable* t, sqlite3_stmt* s, const std::string& name) {
  const int rc = sqlite3_step(s);
  if (rc == SQLITE_DONE) return Status();
  const int ext = sqlite3_extended_errcode(t->db);
  std::string message = sqlite3_errmsg(t->db);
  if (ext == SQLITE_CONSTRAINT_UNIQUE) message = "a clip named '" + name + "' is already in " + t->name;
  if (ext == SQLITE_CONSTRAINT_PRIMARYKEY) message = "a clip with that rowid is already in " + t->name;
  if (ext == SQLITE_CONSTRAINT_NOTNULL) message = "a clip needs a name";
  return Status(ErrorCode::kIo, message);
}

struct Statement {
  sqlite3_stmt* s = nullptr;
  ~Statement() { sqlite3_finalize(s); }
};

Status prepare(LibraryTable* t, const std::string& sql, Statement* out) {
  if (sqlite3_prepare_v2(t->db, sql.c_str(), -1, &out->s, nullptr) != SQLITE_OK) {
    return Status(ErrorCode::kIo, sqlite3_errmsg(t->db));
  }
  return Status();
}

// Columns an INSERT must leave NULL: they come from the stream or are query parameters.
Status check_computed_columns(LibraryTable* t, sqlite3_value** cols) {
  for (int h = 0; h < static_cast<int>(Hidden::kCount); ++h) {
    if (h == static_cast<int>(Hidden::kMotion) || h == static_cast<int>(Hidden::kHash)) continue;
    if (sqlite3_value_type(cols[t->hidden_index(static_cast<Hidden>(h))]) != SQLITE_NULL) {
      return Status(ErrorCode::kInvalidArgument, std::string("column '") + hidden_column_name(static_cast<Hidden>(h)) +
                                                     "' is computed from the stream; leave it out of the INSERT");
    }
  }
  return Status();
}

// A rowid a clip may take: its chunk rows' keys hold it in 32 bits (library_schema.h).
Status check_rowid(sqlite3_int64 id) {
  if (id < 1 || id > kMaxClipId) {
    return Status(ErrorCode::kLimit, "rowid " + std::to_string(id) + " is outside 1.." + std::to_string(kMaxClipId));
  }
  return Status();
}

// The rowid of a clip inserted without one: one more than the largest, as
// SQLite picks; past kMaxClipId (the chunk keys hold 32 bits) the smallest
// free one; an error only when every rowid 1..kMaxClipId is taken.
StatusOr<sqlite3_int64> free_rowid(LibraryTable* t) {
  const std::string table = t->clip_table();
  Statement s;
  MOTION_RETURN_IF_ERROR(prepare(t,
                                 "SELECT CASE WHEN coalesce(max(id), 0) < ?1 THEN coalesce(max(id), 0) + 1 "
                                 "WHEN NOT EXISTS (SELECT 1 FROM " +
                                     table + " WHERE id = 1) THEN 1 ELSE (SELECT min(id) + 1 FROM " + table +
                                     " c WHERE id < ?1 AND NOT EXISTS (SELECT 1 FROM " + table +
                                     " d WHERE d.id = c.id + 1)) END FROM " + table,
                                 &s));
  sqlite3_bind_int64(s.s, 1, kMaxClipId);
  if (sqlite3_step(s.s) != SQLITE_ROW) return Status(ErrorCode::kIo, sqlite3_errmsg(t->db));
  if (sqlite3_column_type(s.s, 0) == SQLITE_NULL) {
    return Status(ErrorCode::kLimit, t->name + " is full: every rowid 1.." + std::to_string(kMaxClipId) + " is taken");
  }
  return static_cast<sqlite3_int64>(sqlite3_column_int64(s.s, 0));
}

// A hash given by an INSERT or UPDATE: an INTEGER (the 64-bit content hash),
// never coerced from another type.
StatusOr<std::int64_t> given_hash(sqlite3_value* v, const std::string& name) {
  if (sqlite3_value_type(v) == SQLITE_INTEGER) return static_cast<std::int64_t>(sqlite3_value_int64(v));
  return Status(ErrorCode::kInvalidArgument, "clip '" + name +
                                                 "': hash must be an INTEGER (a 64-bit content hash), not " +
                                                 sql_type_name(sqlite3_value_type(v)));
}

Status insert_clip(LibraryTable* t, sqlite3_value* rowid, sqlite3_value** cols, sqlite3_int64* out_rowid) {
  if (sqlite3_value_type(cols[0]) == SQLITE_NULL) return Status(ErrorCode::kInvalidArgument, "a clip needs a name");
  const std::string name = value_text(cols[0]);
  MOTION_RETURN_IF_ERROR(check_computed_columns(t, cols));
  sqlite3_value* motion = cols[t->hidden_index(Hidden::kMotion)];
  if (sqlite3_value_type(motion) == SQLITE_NULL) {
    return Status(ErrorCode::kInvalidArgument,
                  "clip '" + name + "': motion is NULL; give BVH text or a motion stream BLOB");
  }
  sqlite3_int64 id = 0;
  if (sqlite3_value_type(rowid) != SQLITE_NULL) {
    id = sqlite3_value_int64(rowid);
    MOTION_RETURN_IF_ERROR(check_rowid(id));
  } else {
    MOTION_ASSIGN_OR_RETURN(id, free_rowid(t));
  }
  sqlite3_value* hash_value = cols[t->hidden_index(Hidden::kHash)];
  std::optional<std::int64_t> hash;
  if (sqlite3_value_type(hash_value) != SQLITE_NULL) {
    MOTION_ASSIGN_OR_RETURN(hash, given_hash(hash_value, name));
  }
  MOTION_ASSIGN_OR_RETURN(NewStream n, stream_from_value(t, motion, "clip '" + name + "'"));
  MOTION_ASSIGN_OR_RETURN(const bool digest, t->has_digest());
  std::string sql = "INSERT INTO " + t->clip_table() +
                    "(id, name, hash, frames, frame_time, codec, mode, levels, bytes" + (digest ? ", digest" : "");
  std::string values = std::string("?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9") + (digest ? ", ?10" : "");
  for (int i = 0; i < t->user_columns(); ++i) {
    sql += ", c" + std::to_string(i);
    values += ", ?" + std::to_string(kFirstUserParameter + i);
  }
  sql += ") VALUES(" + values + ")";
  Statement s;
  MOTION_RETURN_IF_ERROR(prepare(t, sql, &s));
  sqlite3_bind_int64(s.s, 1, id);
  sqlite3_bind_value(s.s, 2, cols[0]);
  bind_stream_facts(s.s, n, hash.value_or(n.hash));
  for (int i = 0; i < t->user_columns(); ++i) sqlite3_bind_value(s.s, kFirstUserParameter + i, cols[1 + i]);
  MOTION_RETURN_IF_ERROR(step_clip_write(t, s.s, name));
  // Any failure from here on is undone by SQLite's statement rollback.
  MOTION_RETURN_IF_ERROR(t->store.write_stream(id, n.bytes, n.info, n.heads));
  MOTION_ASSIGN_OR_RETURN(const bool indexed, t->boxes.present());
  const Clip* decoded = n.decoded ? &*n.decoded : nullptr;
  if (indexed)
    MOTION_RETURN_IF_ERROR(with_clip(name, t->boxes.add(id, n.bytes.data(), n.bytes.size(), n.info, decoded)));
  MOTION_RETURN_IF_ERROR(with_clip(name, t->poses.add(id, n.bytes.data(), n.bytes.size(), n.info, decoded)));
  *out_rowid = id;
  return Status();
}

// Compares an UPDATE's read-only columns with the stored facts (an
// assignment that changes one is an error); returns the stored hash.
StatusOr<std::int64_t> check_read_only(LibraryTable* t, sqlite3_int64 id, sqlite3_value** cols) {
  Statement s;
  MOTION_RETURN_IF_ERROR(prepare(
      t, "SELECT frames, frame_time, codec, mode, levels, bytes, hash FROM " + t->clip_table() + " WHERE id = ?1", &s));
  sqlite3_bind_int64(s.s, 1, id);
  if (sqlite3_step(s.s) != SQLITE_ROW) return Status(ErrorCode::kCorrupt, "no clip with rowid " + std::to_string(id));
  const Hidden facts[] = {Hidden::kFrames, Hidden::kFrameTime, Hidden::kCodec,
                          Hidden::kMode,   Hidden::kLevels,    Hidden::kBytes};
  for (int i = 0; i < 6; ++i) {
    sqlite3_value* v = cols[t->hidden_index(facts[i])];
    if (sqlite3_value_nochange(v)) continue;
    sqlite3_value* stored = sqlite3_column_value(s.s, i);
    const bool same = sqlite3_value_type(v) == sqlite3_value_type(stored) && value_text(v) == value_text(stored);
    if (!same) {
      return Status(ErrorCode::kInvalidArgument, std::string("column '") + hidden_column_name(facts[i]) +
                                                     "' is read-only (it comes from the stream; set motion instead)");
    }
  }
  return static_cast<std::int64_t>(sqlite3_column_int64(s.s, 6));
}

Status update_clip(LibraryTable* t, sqlite3_int64 old_id, sqlite3_value* new_rowid, sqlite3_value** cols) {
  if (sqlite3_value_type(cols[0]) == SQLITE_NULL) return Status(ErrorCode::kInvalidArgument, "a clip needs a name");
  const std::string name = value_text(cols[0]);
  const sqlite3_int64 new_id = sqlite3_value_int64(new_rowid);
  MOTION_RETURN_IF_ERROR(check_rowid(new_id));
  MOTION_ASSIGN_OR_RETURN(const std::int64_t old_hash, check_read_only(t, old_id, cols));
  sqlite3_value* motion = cols[t->hidden_index(Hidden::kMotion)];
  std::optional<NewStream> n;
  if (!sqlite3_value_nochange(motion)) {
    MOTION_ASSIGN_OR_RETURN(NewStream fresh, stream_from_value(t, motion, "clip '" + name + "'"));
    n = std::move(fresh);
  }
  sqlite3_value* hash_value = cols[t->hidden_index(Hidden::kHash)];
  std::optional<std::int64_t> hash;
  if (!sqlite3_value_nochange(hash_value) && sqlite3_value_type(hash_value) != SQLITE_NULL) {
    MOTION_ASSIGN_OR_RETURN(hash, given_hash(hash_value, name));
  }
  // A new stream gets the hash of its value, unless the UPDATE sets a hash other than the old one.
  const bool hash_given = hash && (!n || *hash != old_hash);
  MOTION_ASSIGN_OR_RETURN(const bool digest, t->has_digest());
  std::string sql = "UPDATE " + t->clip_table() + " SET id = ?1, name = ?2";
  for (int i = 0; i < t->user_columns(); ++i) {
    sql += ", c" + std::to_string(i) + " = ?" + std::to_string(kFirstUserParameter + i);
  }
  if (n) {
    sql += ", hash = ?3, frames = ?4, frame_time = ?5, codec = ?6, mode = ?7, levels = ?8, bytes = ?9";
    if (digest) sql += ", digest = ?10";
  } else if (hash_given) {
    sql += ", hash = ?3";
  }
  const int old_id_parameter = kFirstUserParameter + t->user_columns();
  sql += " WHERE id = ?" + std::to_string(old_id_parameter);
  Statement s;
  MOTION_RETURN_IF_ERROR(prepare(t, sql, &s));
  sqlite3_bind_int64(s.s, 1, new_id);
  sqlite3_bind_value(s.s, 2, cols[0]);
  if (n) bind_stream_facts(s.s, *n, n->hash);
  if (hash_given) sqlite3_bind_int64(s.s, 3, *hash);
  for (int i = 0; i < t->user_columns(); ++i) sqlite3_bind_value(s.s, kFirstUserParameter + i, cols[1 + i]);
  sqlite3_bind_int64(s.s, old_id_parameter, old_id);
  MOTION_RETURN_IF_ERROR(step_clip_write(t, s.s, name));
  MOTION_ASSIGN_OR_RETURN(const bool indexed, t->boxes.present());
  if (new_id != old_id) {
    MOTION_RETURN_IF_ERROR(t->store.move_stream(old_id, new_id));
    if (indexed) MOTION_RETURN_IF_ERROR(t->boxes.move(old_id, new_id));
  }
  if (n) {
    MOTION_RETURN_IF_ERROR(t->store.delete_stream(new_id));
    MOTION_RETURN_IF_ERROR(t->store.write_stream(new_id, n->bytes, n->info, n->heads));
    if (indexed) {
      MOTION_RETURN_IF_ERROR(t->boxes.remove(new_id));
      MOTION_RETURN_IF_ERROR(with_clip(
          name, t->boxes.add(new_id, n->bytes.data(), n->bytes.size(), n->info, n->decoded ? &*n->decoded : nullptr)));
    }
  }
  MOTION_RETURN_IF_ERROR(with_clip(name, t->poses.update(old_id, new_id, n ? n->bytes.data() : nullptr,
                                                         n ? n->bytes.size() : 0, n ? &n->info : nullptr)));
  return Status();
}

Status delete_clip(LibraryTable* t, sqlite3_int64 id) {
  Statement s;
  MOTION_RETURN_IF_ERROR(prepare(t, "DELETE FROM " + t->clip_table() + " WHERE id = ?1", &s));
  sqlite3_bind_int64(s.s, 1, id);
  if (sqlite3_step(s.s) != SQLITE_DONE) return Status(ErrorCode::kIo, sqlite3_errmsg(t->db));
  MOTION_RETURN_IF_ERROR(t->store.delete_stream(id));
  MOTION_RETURN_IF_ERROR(t->poses.remove(id));
  MOTION_ASSIGN_OR_RETURN(const bool indexed, t->boxes.present());
  return indexed ? t->boxes.remove(id) : Status();
}

int x_update(sqlite3_vtab* vt, int argc, sqlite3_value** argv, sqlite3_int64* rowid) {
  return guarded_vtab(vt, as_table(vt)->db, [&] {
    LibraryTable* t = as_table(vt);
    Status s;
    if (argc == 1) {
      s = delete_clip(t, sqlite3_value_int64(argv[0]));
    } else if (sqlite3_value_type(argv[0]) == SQLITE_NULL && t->command_column &&
               sqlite3_value_type(argv[2 + t->command_index()]) != SQLITE_NULL) {
      s = run_command(t, argv[2 + t->command_index()]);
    } else if (sqlite3_value_type(argv[0]) == SQLITE_NULL) {
      s = insert_clip(t, argv[1], argv + 2, rowid);
    } else {
      s = update_clip(t, sqlite3_value_int64(argv[0]), argv[1], argv + 2);
    }
    return s.ok() ? SQLITE_OK : fail(vt, t->db, s);
  });
}

}  // namespace

void add_write_methods(sqlite3_module* m) { m->xUpdate = x_update; }

}  // namespace motion::sql::library
