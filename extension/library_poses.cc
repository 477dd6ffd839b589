#include "library_poses.h"

#include <cstdlib>
#include <cstring>
#include <optional>
#include <utility>

#include "library_boxes.h"
#include "library_schema.h"
#include "pose_feature.h"
#include "shared/library_hash.h"
#include "sql_statement.h"

namespace motion::sql::library {
namespace {

Status sqlite_error(sqlite3* db, const std::string& what) {
  return Status(ErrorCode::kIo, what + ": " + sqlite3_errmsg(db));
}

Status prepare(sqlite3* db, const std::string& sql, Stmt* out) { return prepare_stmt(db, sql, out, sql); }

// Runs one statement with integer parameters to its end.
Status run(sqlite3* db, const std::string& sql, std::initializer_list<std::int64_t> args, const char* what) {
  Stmt s;
  MOTION_RETURN_IF_ERROR(prepare(db, sql, &s));
  int i = 1;
  for (std::int64_t a : args) sqlite3_bind_int64(s.s, i++, a);
  if (sqlite3_step(s.s) != SQLITE_DONE) return sqlite_error(db, what);
  return Status();
}

}  // namespace

std::string create_pose_table_sql(const std::string& schema, const std::string& table) {
  return "CREATE TABLE " + shadow_table(schema, table, "pose") +
         "(clip INTEGER PRIMARY KEY, frames INTEGER NOT NULL, frame_time REAL NOT NULL, header INTEGER NOT NULL, "
         "digest INTEGER NOT NULL, data BLOB);";
}

std::string PoseIndex::table() const { return shadow_table(schema_, table_, "pose"); }

Status PoseIndex::exec(const std::string& sql) const { return exec_sql(db_, sql); }

StatusOr<bool> PoseIndex::present() const {
  Stmt s;
  MOTION_RETURN_IF_ERROR(prepare(
      db_, "SELECT 1 FROM " + quote_identifier(schema_) + ".sqlite_master WHERE type = 'table' AND name = ?1", &s));
  const std::string name = table_ + "_pose";
  sqlite3_bind_text(s.s, 1, name.c_str(), -1, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(s.s);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) return sqlite_error(db_, "looking up " + name);
  return rc == SQLITE_ROW;
}

Status PoseIndex::reset() const {
  MOTION_ASSIGN_OR_RETURN(const bool has, present());
  return exec(has ? "DELETE FROM " + table() : create_pose_table_sql(schema_, table_));
}

Status PoseIndex::drop() const { return exec("DROP TABLE IF EXISTS " + table()); }

Status PoseIndex::rename(const std::string& to) const {
  MOTION_ASSIGN_OR_RETURN(const bool has, present());
  if (!has) return Status();
  return exec("ALTER TABLE " + table() + " RENAME TO " + quote_identifier(to + "_pose"));
}

StatusOr<PoseIndex::Row> PoseIndex::row_of(const std::uint8_t* data, std::size_t size, const StreamInfo& info,
                                           const Clip* decoded) {
  Row r;
  r.frames = info.frames;
  r.frame_time = info.frame_time;
  r.header = header_hash(data, info);
  if (info.frames <= 0) return r;
  std::optional<Clip> own;
  if (decoded == nullptr) {
    MOTION_ASSIGN_OR_RETURN(own, decode_stream(data, size));
    decoded = &*own;
  }
  StatusOr<pose::Features> f = pose::compute_features(*decoded);
  if (!f.ok()) return r;  // not a humanoid: a row without features (motion_effectors says why)
  r.data = pose::pack_features(*f);
  r.has_data = true;
  return r;
}

Status PoseIndex::add(std::int64_t clip, const std::uint8_t* data, std::size_t size, const StreamInfo& info,
                      const Clip* decoded) const {
  MOTION_ASSIGN_OR_RETURN(const bool has, present());
  if (!has) return Status();
  MOTION_ASSIGN_OR_RETURN(const Row r, row_of(data, size, info, decoded));
  Stmt s;
  MOTION_RETURN_IF_ERROR(prepare(
      db_, "INSERT INTO " + table() + "(clip, frames, frame_time, header, digest, data) VALUES(?1, ?2, ?3, ?4, ?5, ?6)",
      &s));
  sqlite3_bind_int64(s.s, 1, clip);
  sqlite3_bind_int64(s.s, 2, r.frames);
  sqlite3_bind_double(s.s, 3, r.frame_time);
  sqlite3_bind_int64(s.s, 4, r.header);
  sqlite3_bind_int64(s.s, 5, ::motion::library::content_hash_sql(r.data.data(), r.data.size()));
  if (r.has_data) sqlite3_bind_blob64(s.s, 6, r.data.data(), r.data.size(), SQLITE_STATIC);
  if (sqlite3_step(s.s) != SQLITE_DONE) return sqlite_error(db_, "storing a clip's pose features");
  return Status();
}

Status PoseIndex::update(std::int64_t old_id, std::int64_t new_id, const std::uint8_t* data, std::size_t size,
                         const StreamInfo* info) const {
  MOTION_ASSIGN_OR_RETURN(const bool has, present());
  if (!has) return Status();
  if (new_id != old_id) {
    MOTION_RETURN_IF_ERROR(run(db_, "UPDATE " + table() + " SET clip = ?2 WHERE clip = ?1", {old_id, new_id},
                               "moving a clip's pose features"));
  }
  if (!data) return Status();
  MOTION_RETURN_IF_ERROR(remove(new_id));
  return add(new_id, data, size, *info);
}

Status PoseIndex::remove(std::int64_t clip) const {
  MOTION_ASSIGN_OR_RETURN(const bool has, present());
  if (!has) return Status();
  return run(db_, "DELETE FROM " + table() + " WHERE clip = ?1", {clip}, "deleting a clip's pose features");
}

// A row of the first format (positions to 1/1024 of the height), read as it
// is until 'rebuild': its digest must fit its bytes, and each value lie within
// the rounding of the 1/256 the stream now gives (2 units).
std::string PoseIndex::check_version_1(sqlite3_stmt* s, const Row& want) {
  const auto* stored = static_cast<const std::uint8_t*>(sqlite3_column_blob(s, 4));
  const auto bytes = static_cast<std::size_t>(sqlite3_column_bytes(s, 4));
  if (sqlite3_column_int64(s, 3) != ::motion::library::content_hash_sql(stored, bytes)) {
    return "its pose row does not describe its stream";
  }
  StatusOr<pose::Features> got = pose::unpack_features(stored, bytes, want.frame_time);
  StatusOr<pose::Features> now = pose::unpack_features(want.data.data(), want.data.size(), want.frame_time);
  if (!got.ok() || !now.ok() || got->frames != now->frames || got->roles.root != now->roles.root ||
      got->roles.effector != now->roles.effector) {
    return "its pose features differ from the stream";
  }
  for (std::size_t i = 0; i < got->q.size(); ++i) {
    if (std::abs(got->q[i] - now->q[i]) > pose::kStoredStep / 2) return "its pose features differ from the stream";
  }
  return "";
}

StatusOr<std::string> PoseIndex::check(std::int64_t clip, const std::uint8_t* data, std::size_t size,
                                       const StreamInfo& info) const {
  MOTION_ASSIGN_OR_RETURN(const Row want, row_of(data, size, info));
  Stmt s;
  MOTION_RETURN_IF_ERROR(
      prepare(db_, "SELECT frames, frame_time, header, digest, data FROM " + table() + " WHERE clip = ?1", &s));
  sqlite3_bind_int64(s.s, 1, clip);
  if (sqlite3_step(s.s) != SQLITE_ROW) return std::string("its pose row is missing");
  const auto* stored = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.s, 4));
  const auto bytes = static_cast<std::size_t>(sqlite3_column_bytes(s.s, 4));
  if (sqlite3_column_int64(s.s, 0) != want.frames || sqlite3_column_double(s.s, 1) != want.frame_time ||
      sqlite3_column_int64(s.s, 2) != want.header) {
    return std::string("its pose row does not describe its stream");
  }
  if (want.has_data && pose::features_version(stored, bytes) == 1) return check_version_1(s.s, want);
  if (sqlite3_column_int64(s.s, 3) != ::motion::library::content_hash_sql(want.data.data(), want.data.size())) {
    return std::string("its pose row does not describe its stream");
  }
  const bool null = sqlite3_column_type(s.s, 4) == SQLITE_NULL;
  if (null != !want.has_data || bytes != want.data.size() ||
      (bytes > 0 && std::memcmp(stored, want.data.data(), bytes) != 0)) {
    return std::string("its pose features differ from the stream");
  }
  return std::string();
}

StatusOr<std::int64_t> PoseIndex::rows() const {
  Stmt s;
  MOTION_RETURN_IF_ERROR(prepare(db_, "SELECT count(*) FROM " + table(), &s));
  if (sqlite3_step(s.s) != SQLITE_ROW) return sqlite_error(db_, "counting pose rows");
  return static_cast<std::int64_t>(sqlite3_column_int64(s.s, 0));
}

}  // namespace motion::sql::library
