// motion_library's commands, FTS5's style (docs/library.md, "Maintenance"):
//
//   INSERT INTO lib(lib) VALUES('rebuild');          -- (re)builds the spatial index from the streams
//   INSERT INTO lib(lib) VALUES('integrity-check');  -- checks it against the streams
//
// Both read every clip's stream through ClipStore, so each is checked as any
// read is (CRCs, the clip row's facts and digest) before it is summarised.
#include <cstring>
#include <functional>
#include <map>
#include <string>
#include <utility>

#include "library_vtab.h"
#include "sql_statement.h"

namespace motion::sql::library {
namespace {

Status prepare(sqlite3* db, const std::string& sql, Stmt* out) {
  return prepare_stmt(db, sql, out, "a library command's statement");
}

// Calls `each(id, what, stream)` for every clip in rowid order with its whole
// stream, read and checked as the `motion` column reads it.
Status for_each_stream(LibraryTable* t,
                       const std::function<Status(std::int64_t, const std::string&, const PartialStream&)>& each) {
  MOTION_ASSIGN_OR_RETURN(const bool digest, t->has_digest());
  Stmt rows;
  MOTION_RETURN_IF_ERROR(prepare(t->db,
                                 std::string("SELECT id, name, frames, frame_time, codec, mode, levels, bytes, ") +
                                     (digest ? "digest" : "NULL") + " FROM " + t->clip_table() + " ORDER BY id",
                                 &rows));
  int rc;
  while ((rc = sqlite3_step(rows.s)) == SQLITE_ROW) {
    const std::int64_t id = sqlite3_column_int64(rows.s, 0);
    const char* name = reinterpret_cast<const char*>(sqlite3_column_text(rows.s, 1));
    const std::string what = std::string("clip '") + (name ? name : "") + "'";
    ClipBinding binding = read_binding(rows.s, 2, digest, what);
    MOTION_ASSIGN_OR_RETURN(PartialStream s, t->store.read_header(id, std::move(binding)));
    MOTION_RETURN_IF_ERROR(t->store.read_chunks(id, all_chunks(s.info), &s));
    MOTION_RETURN_IF_ERROR(each(id, what, s));
  }
  if (rc != SQLITE_DONE) return Status(ErrorCode::kIo, sqlite3_errmsg(t->db));
  return Status();
}

Status rebuild_poses(LibraryTable* t);
Status check_poses(LibraryTable* t);
Status check_models(LibraryTable* t);
Status rebuild_models(LibraryTable* t);

Status rebuild(LibraryTable* t) {
  MOTION_RETURN_IF_ERROR(rebuild_models(t));
  MOTION_RETURN_IF_ERROR(rebuild_poses(t));
  MOTION_ASSIGN_OR_RETURN(const int present, t->boxes.tables_present());
  if (present == 3) {
    // Emptied rather than dropped: a DROP TABLE fails while this INSERT runs.
    for (const char* suffix : {"bbox", "boxclip", "skeleton"}) {
      char* err = nullptr;
      const std::string sql = "DELETE FROM " + t->boxes.table(suffix);
      if (sqlite3_exec(t->db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
        Status s(ErrorCode::kIo, err ? err : sqlite3_errmsg(t->db));
        sqlite3_free(err);
        return s;
      }
    }
  } else {
    MOTION_RETURN_IF_ERROR(t->boxes.create());
  }
  MOTION_RETURN_IF_ERROR(for_each_stream(t, [&](std::int64_t id, const std::string& what, const PartialStream& s) {
    const Status added = t->boxes.add(id, s.bytes.data(), s.bytes.size(), s.info);
    return added.ok() ? added : Status(added.code(), what + ": " + added.message());
  }));
  return t->boxes.release_rtree();  // after the DELETE of an empty table's rows too
}

Status damaged(const LibraryTable* t, const std::string& what) {
  return Status(ErrorCode::kCorrupt, t->name + ": integrity-check: " + what + " (INSERT INTO " + t->name + "(" +
                                         t->name + ") VALUES('rebuild') makes the index again)");
}

// Checks one clip's index row and boxes against its stream (they must be
// exactly what it makes); adds its box count to *boxes.
Status check_clip(LibraryTable* t, std::int64_t id, const std::string& what, const PartialStream& s,
                  std::int64_t* boxes) {
  const StreamInfo& info = s.info;
  Stmt row;
  MOTION_RETURN_IF_ERROR(prepare(t->db,
                                 "SELECT c.frames, c.nodes, c.block, c.bits, c.header, k.names FROM " +
                                     t->boxes.table("boxclip") + " c LEFT JOIN " + t->boxes.table("skeleton") +
                                     " k ON k.id = c.skeleton WHERE c.clip = ?1",
                                 &row));
  sqlite3_bind_int64(row.s, 1, id);
  if (sqlite3_step(row.s) != SQLITE_ROW) return damaged(t, what + ": its index row is missing");
  const std::vector<std::uint8_t> names = pack_names(info.skeleton);
  const bool same_names =
      sqlite3_column_type(row.s, 5) == SQLITE_BLOB &&
      static_cast<std::size_t>(sqlite3_column_bytes(row.s, 5)) == names.size() &&
      (names.empty() || std::memcmp(sqlite3_column_blob(row.s, 5), names.data(), names.size()) == 0);
  if (sqlite3_column_int64(row.s, 0) != info.frames || sqlite3_column_int64(row.s, 1) != info.skeleton.node_count() ||
      sqlite3_column_int64(row.s, 2) != kBoxFrames || sqlite3_column_int64(row.s, 3) != kBoundBits ||
      sqlite3_column_int64(row.s, 4) != header_hash(s.bytes.data(), info) || !same_names) {
    return damaged(t, what + ": its index row does not describe its stream");
  }
  MOTION_ASSIGN_OR_RETURN(const std::vector<BlockBoxes> expected, stream_blocks(s.bytes.data(), s.bytes.size(), info));
  Stmt get;
  MOTION_RETURN_IF_ERROR(
      prepare(t->db, "SELECT x0, x1, y0, y1, z0, z1, nodes FROM " + t->boxes.table("bbox") + " WHERE id = ?1", &get));
  for (const BlockBoxes& b : expected) {
    sqlite3_reset(get.s);
    sqlite3_bind_int64(get.s, 1, box_id(id, b.block));
    const std::string box =
        what + ": the boxes of frames " + std::to_string(b.body.first) + ".." + std::to_string(b.body.last);
    if (sqlite3_step(get.s) != SQLITE_ROW) return damaged(t, box + " are missing");
    bool same = sqlite3_column_type(get.s, 6) == SQLITE_BLOB &&
                static_cast<std::size_t>(sqlite3_column_bytes(get.s, 6)) == b.nodes.size() &&
                (b.nodes.empty() || std::memcmp(sqlite3_column_blob(get.s, 6), b.nodes.data(), b.nodes.size()) == 0);
    for (int k = 0; k < 3; ++k) {
      same = same && sqlite3_column_double(get.s, 2 * k) == b.body.lo[k] &&
             sqlite3_column_double(get.s, 2 * k + 1) == b.body.hi[k];
    }
    if (!same) return damaged(t, box + " differ from the stream");
  }
  *boxes += static_cast<std::int64_t>(expected.size());
  return Status();
}

StatusOr<std::int64_t> count_rows(LibraryTable* t, const char* suffix) {
  Stmt s;
  MOTION_RETURN_IF_ERROR(prepare(t->db, "SELECT count(*) FROM " + t->boxes.table(suffix), &s));
  if (sqlite3_step(s.s) != SQLITE_ROW) return Status(ErrorCode::kIo, sqlite3_errmsg(t->db));
  return static_cast<std::int64_t>(sqlite3_column_int64(s.s, 0));
}

Status integrity_check(LibraryTable* t) {
  MOTION_RETURN_IF_ERROR(check_models(t));
  MOTION_RETURN_IF_ERROR(check_poses(t));
  MOTION_ASSIGN_OR_RETURN(const bool indexed, t->boxes.present());
  if (!indexed) return Status();  // a table made before the index: nothing to check (docs/library.md)
  std::int64_t clips = 0;
  std::int64_t boxes = 0;
  MOTION_RETURN_IF_ERROR(for_each_stream(t, [&](std::int64_t id, const std::string& what, const PartialStream& s) {
    ++clips;
    return check_clip(t, id, what, s, &boxes);
  }));
  MOTION_ASSIGN_OR_RETURN(const std::int64_t box_rows, count_rows(t, "bbox"));
  if (box_rows != boxes) {
    return damaged(t,
                   "the index holds " + std::to_string(box_rows) + " boxes, the streams make " + std::to_string(boxes));
  }
  MOTION_ASSIGN_OR_RETURN(const std::int64_t clip_rows, count_rows(t, "boxclip"));
  if (clip_rows != clips) {
    return damaged(
        t, "the index has rows for " + std::to_string(clip_rows) + " clips, the table holds " + std::to_string(clips));
  }
  return Status();
}

// The pose features (library_poses.h): made again from every stream; checked against them.
Status rebuild_poses(LibraryTable* t) {
  MOTION_RETURN_IF_ERROR(t->poses.reset());
  return for_each_stream(t, [&](std::int64_t id, const std::string& what, const PartialStream& s) {
    const Status added = t->poses.add(id, s.bytes.data(), s.bytes.size(), s.info);
    return added.ok() ? added : Status(added.code(), what + ": " + added.message());
  });
}

Status check_poses(LibraryTable* t) {
  MOTION_ASSIGN_OR_RETURN(const bool present, t->poses.present());
  if (!present) return Status();  // a table made before the pose features
  std::int64_t clips = 0;
  MOTION_RETURN_IF_ERROR(for_each_stream(t, [&](std::int64_t id, const std::string& what, const PartialStream& s) {
    ++clips;
    MOTION_ASSIGN_OR_RETURN(const std::string differs, t->poses.check(id, s.bytes.data(), s.bytes.size(), s.info));
    return differs.empty() ? Status() : damaged(t, what + ": " + differs);
  }));
  MOTION_ASSIGN_OR_RETURN(const std::int64_t rows, t->poses.rows());
  if (rows != clips) {
    return damaged(t, "the pose features have rows for " + std::to_string(rows) + " clips, the table holds " +
                          std::to_string(clips));
  }
  return Status();
}

// The shared skeletons (library_models.h): the references the header rows
// make, by model row. Every clip's header is read (and so checked) by
// for_each_stream before this runs.
using References = std::map<std::int64_t, std::int64_t>;  // model row -> header rows that refer to it

StatusOr<References> count_references(LibraryTable* t) {
  Stmt rows;
  MOTION_RETURN_IF_ERROR(prepare(
      t->db, "SELECT id, data FROM " + shadow_table(t->schema, t->name, "chunk") + " WHERE id BETWEEN ?1 AND ?2",
      &rows));
  sqlite3_bind_int64(rows.s, 1, header_key(1));
  sqlite3_bind_int64(rows.s, 2, header_key(kMaxClipId));
  References refs;
  int rc;
  while ((rc = sqlite3_step(rows.s)) == SQLITE_ROW) {
    const std::string what = "the header row of clip row " + std::to_string(sqlite3_column_int64(rows.s, 0) >> 26);
    StatusOr<ModelReference> ref =
        read_model_reference(static_cast<const std::uint8_t*>(sqlite3_column_blob(rows.s, 1)),
                             static_cast<std::size_t>(sqlite3_column_bytes(rows.s, 1)), what);
    if (!ref.ok()) return damaged(t, ref.status().message());
    ++refs[ref->model];
  }
  if (rc != SQLITE_DONE) return Status(ErrorCode::kIo, sqlite3_errmsg(t->db));
  return refs;
}

Status check_models(LibraryTable* t) {
  MOTION_ASSIGN_OR_RETURN(const bool shared, t->store.shares_skeletons());
  if (!shared) return Status();  // a table made before the shared skeletons
  MOTION_RETURN_IF_ERROR(for_each_stream(t, [](std::int64_t, const std::string&, const PartialStream&) {
    return Status();  // each header is joined with its skeleton and checked by its CRC
  }));
  MOTION_ASSIGN_OR_RETURN(References refs, count_references(t));
  Stmt rows;
  MOTION_RETURN_IF_ERROR(
      prepare(t->db, "SELECT id, refs FROM " + shadow_table(t->schema, t->name, "model") + " ORDER BY id", &rows));
  int rc;
  while ((rc = sqlite3_step(rows.s)) == SQLITE_ROW) {
    const std::int64_t id = sqlite3_column_int64(rows.s, 0);
    const std::int64_t stored = sqlite3_column_int64(rows.s, 1);
    const auto made = refs.find(id);
    const std::int64_t n = made == refs.end() ? 0 : made->second;
    if (stored != n) {
      return damaged(t, "shared skeleton " + std::to_string(id) + " counts " + std::to_string(stored) +
                            " references, the header rows make " + std::to_string(n));
    }
    if (made != refs.end()) refs.erase(made);
  }
  if (rc != SQLITE_DONE) return Status(ErrorCode::kIo, sqlite3_errmsg(t->db));
  if (!refs.empty()) {
    return damaged(t, "shared skeleton " + std::to_string(refs.begin()->first) + " is missing (" +
                          std::to_string(refs.begin()->second) + " header rows refer to it)");
  }
  return Status();
}

// Sets each shared skeleton's count to the references the header rows make
// and removes the rows none refers to (a missing row cannot be made again:
// for_each_stream's reads report its clips).
Status rebuild_models(LibraryTable* t) {
  MOTION_ASSIGN_OR_RETURN(const bool shared, t->store.shares_skeletons());
  if (!shared) return Status();
  MOTION_ASSIGN_OR_RETURN(const References refs, count_references(t));
  const std::string table = shadow_table(t->schema, t->name, "model");
  MOTION_RETURN_IF_ERROR(exec_sql(t->db, "UPDATE " + table + " SET refs = 0"));
  Stmt set;
  MOTION_RETURN_IF_ERROR(prepare(t->db, "UPDATE " + table + " SET refs = ?2 WHERE id = ?1", &set));
  for (const auto& [id, n] : refs) {
    sqlite3_reset(set.s);
    sqlite3_bind_int64(set.s, 1, id);
    sqlite3_bind_int64(set.s, 2, n);
    if (sqlite3_step(set.s) != SQLITE_DONE) return Status(ErrorCode::kIo, sqlite3_errmsg(t->db));
  }
  MOTION_RETURN_IF_ERROR(exec_sql(t->db, "DELETE FROM " + table + " WHERE refs = 0"));
  t->store.begin_reads();
  return Status();
}

}  // namespace

Status run_command(LibraryTable* t, sqlite3_value* command) {
  const unsigned char* text = sqlite3_value_text(command);
  const std::string c = text ? reinterpret_cast<const char*>(text) : "";
  t->store.begin_reads();
  if (sqlite3_value_type(command) == SQLITE_TEXT && c == "rebuild") return rebuild(t);
  if (sqlite3_value_type(command) == SQLITE_TEXT && c == "integrity-check") return integrity_check(t);
  return Status(ErrorCode::kInvalidArgument, t->name + ": unknown command '" + c + "' (INSERT INTO " + t->name + "(" +
                                                 t->name + ") VALUES('rebuild') or VALUES('integrity-check'))");
}

}  // namespace motion::sql::library
