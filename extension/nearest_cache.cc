#include "nearest_cache.h"

#include <algorithm>
#include <cstring>
#include <utility>

#include "library_binding.h"
#include "library_poses.h"
#include "library_schema.h"
#include "motion/codec.h"
#include "shared/library_hash.h"
#include "sql_statement.h"

namespace motion::sql::nearest {
namespace {

constexpr const char* kFn = "motion_nearest";

Status prepare(sqlite3* db, const std::string& sql, Stmt* out) { return prepare_stmt(db, sql, out, kFn); }

Status damaged(const std::string& table, const std::string& what) {
  return Status(ErrorCode::kCorrupt, std::string(kFn) + ": library '" + table + "': " + what +
                                         ": the pose features are damaged (INSERT INTO " + table + "(" + table +
                                         ") VALUES('integrity-check') reports it, VALUES('rebuild') mends it)");
}

std::string text(sqlite3_stmt* s, int col) {
  const unsigned char* t = sqlite3_column_text(s, col);
  return t ? std::string(reinterpret_cast<const char*>(t), static_cast<std::size_t>(sqlite3_column_bytes(s, col)))
           : std::string();
}

// Adds one clip's stored positions to `out` (expanded).
void append(LibraryFeatures* out, ClipFeatures c, const pose::Features* f) {
  c.first = out->lanes.size() / pose::kLanes;
  if (f) {
    c.has = true;
    out->lanes.resize(out->lanes.size() + static_cast<std::size_t>(f->frames) * pose::kLanes);
    pose::expand_features(f->q.data(), f->frames, f->frame_time, out->lanes.data() + c.first * pose::kLanes);
  } else {
    c.has = false;
  }
  out->by_name[c.name] = out->clips.size();
  out->clips.push_back(std::move(c));
}

// From <table>_pose: every clip's row, checked against the clip row.
Status load_rows(sqlite3* db, const std::string& table, LibraryFeatures* out) {
  MOTION_ASSIGN_OR_RETURN(const bool digest, library::has_digest_column(db, "main", table));
  // The header hash of a pose row must be the clip's: the first 8 bytes of
  // its digest, or (tables made before the digest) FNV-1a of its header row.
  const std::string bound = digest ? "c.digest"
                                   : "(SELECT h.data FROM " + library::shadow_table("main", table, "chunk") +
                                         " h WHERE h.id = c.id * 67108864)";
  Stmt s;
  MOTION_RETURN_IF_ERROR(prepare(db,
                                 "SELECT c.id, c.name, c.frames, c.frame_time, p.clip, p.frames, p.frame_time, "
                                 "p.header, p.digest, p.data, " +
                                     bound + " FROM " + library::shadow_table("main", table, "clip") + " c LEFT JOIN " +
                                     library::shadow_table("main", table, "pose") +
                                     " p ON p.clip = c.id ORDER BY c.name",
                                 &s));
  int rc;
  std::int64_t clips = 0;
  while ((rc = sqlite3_step(s.s)) == SQLITE_ROW) {
    ++clips;
    ClipFeatures c;
    c.id = sqlite3_column_int64(s.s, 0);
    c.name = text(s.s, 1);
    c.frames = static_cast<int>(sqlite3_column_int64(s.s, 2));
    const std::string what = "clip '" + c.name + "'";
    if (sqlite3_column_type(s.s, 4) == SQLITE_NULL) return damaged(table, what + ": its pose row is missing");
    std::int64_t header = 0;
    const auto* b = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.s, 10));
    const auto b_size = static_cast<std::size_t>(sqlite3_column_bytes(s.s, 10));
    if (digest && b_size >= 8) {
      std::uint64_t h = 0;
      for (int i = 0; i < 8; ++i) h |= std::uint64_t{b[i]} << (8 * i);
      header = static_cast<std::int64_t>(h);
    } else if (!digest) {
      header = ::motion::library::content_hash_sql(b, b_size);
    }
    const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.s, 9));
    const auto size = static_cast<std::size_t>(sqlite3_column_bytes(s.s, 9));
    const double frame_time = sqlite3_column_double(s.s, 3);
    if (sqlite3_column_int64(s.s, 5) != c.frames || sqlite3_column_double(s.s, 6) != frame_time ||
        sqlite3_column_int64(s.s, 7) != header ||
        sqlite3_column_int64(s.s, 8) != ::motion::library::content_hash_sql(data, size)) {
      return damaged(table, what + ": its pose row does not describe its stream");
    }
    if (sqlite3_column_type(s.s, 9) == SQLITE_NULL) {
      append(out, std::move(c), nullptr);
      continue;
    }
    StatusOr<pose::Features> f = pose::unpack_features(data, size, frame_time);
    if (!f.ok()) return damaged(table, what + ": " + f.status().message());
    if (f->frames != c.frames) return damaged(table, what + ": its pose row does not describe its stream");
    append(out, std::move(c), &*f);
  }
  if (rc != SQLITE_DONE) return Status(ErrorCode::kIo, std::string(kFn) + ": " + sqlite3_errmsg(db));
  library::PoseIndex index(db, "main", table);
  MOTION_ASSIGN_OR_RETURN(const std::int64_t rows, index.rows());
  if (rows != clips) {
    return damaged(table,
                   "it has pose rows for " + std::to_string(rows) + " clips, the table holds " + std::to_string(clips));
  }
  return Status();
}

// Without <table>_pose: every clip decoded (through the table, so read as `motion` is).
Status load_streams(sqlite3* db, const std::string& table, LibraryFeatures* out) {
  Stmt s;
  MOTION_RETURN_IF_ERROR(
      prepare(db, "SELECT rowid, name, motion FROM " + library::quote_identifier(table) + " ORDER BY name", &s));
  int rc;
  while ((rc = sqlite3_step(s.s)) == SQLITE_ROW) {
    ClipFeatures c;
    c.id = sqlite3_column_int64(s.s, 0);
    c.name = text(s.s, 1);
    const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.s, 2));
    const auto size = static_cast<std::size_t>(sqlite3_column_bytes(s.s, 2));
    StatusOr<Clip> clip = decode_stream(data, size);
    if (!clip.ok()) return Status(clip.status().code(), "clip '" + c.name + "': " + clip.status().message());
    c.frames = clip->frames;
    StatusOr<pose::Features> f = pose::compute_features(*clip);
    append(out, std::move(c), f.ok() ? &*f : nullptr);
  }
  if (rc != SQLITE_DONE) return Status(ErrorCode::kIo, std::string(kFn) + ": " + sqlite3_errmsg(db));
  return Status();
}

StatusOr<Version> current(sqlite3* db, const std::string& table) {
  Version v;
  v.table = table;
  v.changes = sqlite3_total_changes64(db);
  // The data version is read while this statement holds a read transaction:
  // the pager has then looked at the file for other connections' commits.
  Stmt s;
  MOTION_RETURN_IF_ERROR(prepare(db, "PRAGMA main.schema_version", &s));
  if (sqlite3_step(s.s) == SQLITE_ROW) v.schema = sqlite3_column_int(s.s, 0);
  if (sqlite3_file_control(db, "main", SQLITE_FCNTL_DATA_VERSION, &v.data_version) != SQLITE_OK) v.data_version = 0;
  return v;
}

}  // namespace

StatusOr<std::shared_ptr<const LibraryFeatures>> load_features(sqlite3* db, const std::string& table) {
  auto out = std::make_shared<LibraryFeatures>();
  out->table = table;
  library::PoseIndex index(db, "main", table);
  MOTION_ASSIGN_OR_RETURN(const bool rows, index.present());
  out->from_rows = rows;
  MOTION_RETURN_IF_ERROR(rows ? load_rows(db, table, out.get()) : load_streams(db, table, out.get()));
  return std::shared_ptr<const LibraryFeatures>(std::move(out));
}

StatusOr<std::shared_ptr<const LibraryFeatures>> Cache::get(sqlite3* db, const std::string& table) {
  MOTION_ASSIGN_OR_RETURN(const Version now, current(db, table));
  if (kept_ && now == version_) return kept_;
  kept_.reset();
  MOTION_ASSIGN_OR_RETURN(std::shared_ptr<const LibraryFeatures> f, load_features(db, table));
  // Kept only outside explicit transactions: a ROLLBACK changes no counter.
  if (sqlite3_get_autocommit(db)) {
    kept_ = f;
    version_ = now;
  }
  return f;
}

}  // namespace motion::sql::nearest
