// motion_library: a virtual table that stores clips split by segment and
// wavelet level, so that a preview, a frame range or a trajectory reads only
// the rows it needs (docs/library.md; idxNum bits in docs/architecture.md).
//
//   CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, style TEXT, codec=ikbp, mode=lossless);
//   INSERT INTO lib(name, style, motion) VALUES ('walk', 'happy', readfile('walk.bvh'));
//   SELECT name, frames, bytes FROM lib;
//   SELECT clip FROM lib WHERE name = 'walk' AND level = 3;                         -- 1/8 rate stream
//   SELECT bvh FROM lib WHERE name = 'walk' AND from_frame = 100 AND to_frame = 199;
//   SELECT trajectory FROM lib WHERE name = 'walk' AND joint = 'LeftHand';            -- [[x,y,z],...]
//
// How it works: <table>_clip holds one row per clip (name, user columns, hash,
// stream facts); <table>_chunk holds the stream header and each chunk in a row
// of its own, keyed by (clip, level, chunk). A read fetches the header, asks
// the codec which chunks it needs (needed_chunks), fetches those rows into a
// buffer of the stream's size and decodes from it.
#include <cstring>
#include <new>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "library_schema.h"
#include "library_store.h"
#include "motion/bvh.h"
#include "motion/json_writer.h"
#include "shared/library_hash.h"
#include "sql_support.h"

namespace motion::sql {
namespace {

using library::ClipStore;
using library::Hidden;
using library::PartialStream;
using library::TableSpec;

// Columns of the cursor's SELECT on <table>_clip.
enum ClipColumn { kId = 0, kName, kHash, kFrames, kFrameTime, kCodec, kMode, kLevels, kBytes, kFirstUser };

// idxNum bits (docs/architecture.md, "The motion library table").
enum IndexBits : int {
  kByRowid = 1,
  kByName = 2,
  kByHash = 4,
  kHasLevel = 8,
  kHasFrom = 16,
  kHasTo = 32,
  kHasJoint = 64,
};

struct LibraryTable {
  sqlite3_vtab base;  // first: SQLite sees a sqlite3_vtab*
  sqlite3* db;
  std::string schema;
  std::string name;
  TableSpec spec;
  ClipStore store;

  LibraryTable(sqlite3* d, std::string s, std::string n, TableSpec sp)
      : base(), db(d), schema(std::move(s)), name(std::move(n)), spec(std::move(sp)), store(db, schema, name) {}

  int user_columns() const { return static_cast<int>(spec.columns.size()); }
  int hidden_index(Hidden h) const { return 1 + user_columns() + static_cast<int>(h); }
  std::string clip_table() const { return library::shadow_table(schema, name, "clip"); }
};

// The columns of the cursor's SELECT on <table>_clip (kId, kName, ...).
std::string clip_columns(const LibraryTable* t) {
  std::string cols = "id, name, hash, frames, frame_time, codec, mode, levels, bytes";
  for (int i = 0; i < t->user_columns(); ++i) cols += ", c" + std::to_string(i);
  return cols;
}

struct LibraryCursor {
  sqlite3_vtab_cursor base;  // first
  sqlite3_stmt* rows = nullptr;
  bool eof = true;
  int level = 0;
  std::optional<int> from;
  std::optional<int> to;
  sqlite3_value* joint = nullptr;
  // A lookup by name selects only id and name (the name index covers them: no
  // table page is read); the other columns come from `details` when asked for.
  bool id_and_name_only = false;
  sqlite3_stmt* details = nullptr;
  std::int64_t details_id = -1;

  LibraryTable* table() const { return reinterpret_cast<LibraryTable*>(base.pVtab); }
  std::int64_t clip_id() const { return sqlite3_column_int64(rows, kId); }
  std::string what() const {
    const char* n = reinterpret_cast<const char*>(sqlite3_column_text(rows, kName));
    return std::string("clip '") + (n ? n : "") + "'";
  }
  // The statement whose current row holds every ClipColumn of this clip.
  StatusOr<sqlite3_stmt*> facts() {
    if (!id_and_name_only) return rows;
    if (details_id == clip_id()) return details;
    LibraryTable* t = table();
    if (!details && sqlite3_prepare_v2(t->db, ("SELECT " + clip_columns(t) + " FROM " + t->clip_table() + " WHERE id = ?1").c_str(),
                                       -1, &details, nullptr) != SQLITE_OK) {
      return Status(ErrorCode::kIo, sqlite3_errmsg(t->db));
    }
    sqlite3_reset(details);
    sqlite3_bind_int64(details, 1, clip_id());
    if (sqlite3_step(details) != SQLITE_ROW) return Status(ErrorCode::kIo, what() + ": " + sqlite3_errmsg(t->db));
    details_id = clip_id();
    return details;
  }
  void reset() {
    sqlite3_finalize(rows);
    rows = nullptr;
    sqlite3_finalize(details);
    details = nullptr;
    details_id = -1;
    id_and_name_only = false;
    sqlite3_value_free(joint);
    joint = nullptr;
    eof = true;
    level = 0;
    from.reset();
    to.reset();
  }
};

LibraryTable* as_table(sqlite3_vtab* vt) { return reinterpret_cast<LibraryTable*>(vt); }
LibraryCursor* as_cursor(sqlite3_vtab_cursor* c) { return reinterpret_cast<LibraryCursor*>(c); }

// The SQLite code for a failed Status: the connection's own error for SQLite
// failures (kIo from ClipStore: SQLITE_BUSY, SQLITE_FULL, a constraint...), else
// what vtab_status says. The message is "motion: <what>".
int fail(sqlite3_vtab* vt, sqlite3* db, const Status& s) {
  const int rc = vtab_status(vt, s);
  if (s.code() == ErrorCode::kIo) {
    const int db_rc = sqlite3_errcode(db);
    if (db_rc != SQLITE_OK && db_rc != SQLITE_ROW && db_rc != SQLITE_DONE) return db_rc;
  }
  return rc;
}

// For xCreate and xConnect, which report through *err: no exception reaches SQLite.
template <typename Body>
int guarded_construct(char** err, Body&& body) noexcept {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return SQLITE_NOMEM;
  } catch (const std::exception& e) {
    *err = sqlite3_mprintf("motion: internal error: %s", e.what());
    return SQLITE_ERROR;
  }
}

Status exec(sqlite3* db, const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    Status s(ErrorCode::kIo, err ? err : sqlite3_errmsg(db));
    sqlite3_free(err);
    return s;
  }
  return Status();
}

// ---- create, connect, destroy, rename ------------------------------------

int construct(sqlite3* db, int argc, const char* const* argv, sqlite3_vtab** out, char** err, bool create) {
  std::vector<std::string> args(argv + 3, argv + argc);
  StatusOr<TableSpec> spec = library::parse_table_arguments(args);
  if (!spec.ok()) {
    *err = sqlite3_mprintf("motion: %s", spec.status().message().c_str());
    return SQLITE_ERROR;
  }
  const std::string schema = argv[1];
  const std::string name = argv[2];
  if (create) {
    Status s = exec(db, library::create_shadow_tables_sql(schema, name, *spec));
    if (!s.ok()) {
      *err = sqlite3_mprintf("motion: %s", s.message().c_str());
      return SQLITE_ERROR;
    }
  }
  int rc = sqlite3_declare_vtab(db, library::declare_vtab_sql(*spec).c_str());
  if (rc != SQLITE_OK) {
    *err = sqlite3_mprintf("motion: motion_library: %s", sqlite3_errmsg(db));
    return rc;
  }
  auto* t = new LibraryTable(db, schema, name, std::move(spec).value());
  *out = &t->base;
  return SQLITE_OK;
}

int x_create(sqlite3* db, void*, int argc, const char* const* argv, sqlite3_vtab** out, char** err) {
  return guarded_construct(err, [&] { return construct(db, argc, argv, out, err, true); });
}

int x_connect(sqlite3* db, void*, int argc, const char* const* argv, sqlite3_vtab** out, char** err) {
  return guarded_construct(err, [&] { return construct(db, argc, argv, out, err, false); });
}

int x_disconnect(sqlite3_vtab* vt) {
  delete as_table(vt);
  return SQLITE_OK;
}

int x_destroy(sqlite3_vtab* vt) {
  return guarded_vtab(vt, [&] {
    LibraryTable* t = as_table(vt);
    t->store.close();
    Status s = exec(t->db, "DROP TABLE IF EXISTS " + library::shadow_table(t->schema, t->name, "chunk") +
                               "; DROP TABLE IF EXISTS " + t->clip_table() + ";");
    if (!s.ok()) return fail(vt, t->db, s);
    delete t;
    return SQLITE_OK;
  });
}

int x_rename(sqlite3_vtab* vt, const char* new_name) {
  return guarded_vtab(vt, [&] {
    LibraryTable* t = as_table(vt);
    t->store.close();
    std::string sql;
    for (const char* suffix : {"clip", "chunk"}) {
      sql += "ALTER TABLE " + library::shadow_table(t->schema, t->name, suffix) + " RENAME TO " +
             library::quote_identifier(std::string(new_name) + "_" + suffix) + ";";
    }
    Status s = exec(t->db, sql);
    if (!s.ok()) return fail(vt, t->db, s);
    t->name = new_name;
    t->store.rename(new_name);
    return SQLITE_OK;
  });
}

int x_shadow_name(const char* suffix) { return library::is_shadow_suffix(suffix) ? 1 : 0; }

// ---- query planning ---------------------------------------------------------

int x_best_index(sqlite3_vtab* vt, sqlite3_index_info* info) {
  LibraryTable* t = as_table(vt);
  // Slots in idxNum bit order: rowid, name, hash, level, from_frame, to_frame, joint.
  const int columns[7] = {-1, 0, t->hidden_index(Hidden::kHash), t->hidden_index(Hidden::kLevel),
                          t->hidden_index(Hidden::kFromFrame), t->hidden_index(Hidden::kToFrame),
                          t->hidden_index(Hidden::kJoint)};
  int chosen[7] = {-1, -1, -1, -1, -1, -1, -1};
  bool unusable[7] = {};
  for (int i = 0; i < info->nConstraint; ++i) {
    const auto& c = info->aConstraint[i];
    if (c.op != SQLITE_INDEX_CONSTRAINT_EQ) continue;
    for (int slot = 0; slot < 7; ++slot) {
      if (c.iColumn != columns[slot]) continue;
      if (!c.usable) {
        unusable[slot] = true;
      } else if (chosen[slot] < 0) {
        chosen[slot] = i;
      }
    }
  }
  // A parameter whose value is not available yet: make the planner find an order where it is.
  for (int slot = 3; slot < 7; ++slot) {
    if (unusable[slot] && chosen[slot] < 0) return SQLITE_CONSTRAINT;
  }
  // One lookup (rowid, else name, else hash); the others SQLite checks itself.
  int lookup = chosen[0] >= 0 ? 0 : chosen[1] >= 0 ? 1 : chosen[2] >= 0 ? 2 : -1;
  int idx_num = 0;
  int argv_index = 1;
  if (lookup >= 0) {
    idx_num |= 1 << lookup;
    info->aConstraintUsage[chosen[lookup]].argvIndex = argv_index++;
    info->aConstraintUsage[chosen[lookup]].omit = 1;
  }
  for (int slot = 3; slot < 7; ++slot) {
    if (chosen[slot] < 0) continue;
    idx_num |= 1 << slot;
    info->aConstraintUsage[chosen[slot]].argvIndex = argv_index++;
    info->aConstraintUsage[chosen[slot]].omit = 1;
  }
  info->idxNum = idx_num;
  if (lookup == 0 || lookup == 1) {
    info->estimatedCost = 10;
    info->estimatedRows = 1;
    info->idxFlags |= SQLITE_INDEX_SCAN_UNIQUE;
  } else if (lookup == 2) {
    info->estimatedCost = 20;
    info->estimatedRows = 2;
  } else {
    info->estimatedCost = 100000;
    info->estimatedRows = 1000;
  }
  if (info->nOrderBy == 1 && info->aOrderBy[0].iColumn == -1 && !info->aOrderBy[0].desc) info->orderByConsumed = 1;
  return SQLITE_OK;
}

// ---- cursors ---------------------------------------------------------------

int x_open(sqlite3_vtab*, sqlite3_vtab_cursor** out) {
  auto* c = new (std::nothrow) LibraryCursor();
  if (!c) return SQLITE_NOMEM;
  *out = &c->base;
  return SQLITE_OK;
}

int x_close(sqlite3_vtab_cursor* cur) {
  LibraryCursor* c = as_cursor(cur);
  c->reset();
  delete c;
  return SQLITE_OK;
}

int x_next(sqlite3_vtab_cursor* cur) {
  LibraryCursor* c = as_cursor(cur);
  const int rc = sqlite3_step(c->rows);
  c->eof = rc != SQLITE_ROW;
  if (rc == SQLITE_ROW || rc == SQLITE_DONE) return SQLITE_OK;
  return fail(cur->pVtab, c->table()->db, Status(ErrorCode::kIo, sqlite3_errmsg(c->table()->db)));
}

std::string value_text(sqlite3_value* v) {
  const unsigned char* s = sqlite3_value_text(v);
  return s ? reinterpret_cast<const char*>(s) : "";
}

// A frame or level parameter: an integer, 0 or more.
StatusOr<int> int_parameter(sqlite3_value* v, const char* column) {
  MOTION_ASSIGN_OR_RETURN(const int x, int_arg(v, column));
  if (x < 0) return Status(ErrorCode::kInvalidArgument, std::string(column) + " must be 0 or more, not " + std::to_string(x));
  return x;
}

int x_filter(sqlite3_vtab_cursor* cur, int idx_num, const char*, int argc, sqlite3_value** argv) {
  return guarded_vtab(cur->pVtab, [&] {
    LibraryCursor* c = as_cursor(cur);
    LibraryTable* t = c->table();
    c->reset();
    c->id_and_name_only = (idx_num & kByName) != 0;
    std::string sql = "SELECT " + (c->id_and_name_only ? std::string("id, name") : clip_columns(t)) + " FROM " + t->clip_table();
    if (idx_num & kByRowid) sql += " WHERE id = ?1";
    if (idx_num & kByName) sql += " WHERE name = ?1";
    if (idx_num & kByHash) sql += " WHERE hash = ?1";
    if (!(idx_num & (kByRowid | kByName))) sql += " ORDER BY id";
    if (sqlite3_prepare_v2(t->db, sql.c_str(), -1, &c->rows, nullptr) != SQLITE_OK) {
      return fail(cur->pVtab, t->db, Status(ErrorCode::kIo, sqlite3_errmsg(t->db)));
    }
    int arg = 0;
    if (idx_num & (kByRowid | kByName | kByHash)) sqlite3_bind_value(c->rows, 1, argv[arg++]);
    bool null_parameter = false;
    const struct {
      int bit;
      const char* column;
    } kParams[] = {{kHasLevel, "level"}, {kHasFrom, "from_frame"}, {kHasTo, "to_frame"}};
    for (const auto& p : kParams) {
      if (!(idx_num & p.bit)) continue;
      sqlite3_value* v = argv[arg++];
      if (sqlite3_value_type(v) == SQLITE_NULL) {
        null_parameter = true;  // "= NULL" matches nothing
        continue;
      }
      StatusOr<int> x = int_parameter(v, p.column);
      if (!x.ok()) return fail(cur->pVtab, t->db, x.status());
      if (p.bit == kHasLevel) c->level = *x;
      if (p.bit == kHasFrom) c->from = *x;
      if (p.bit == kHasTo) c->to = *x;
    }
    if (idx_num & kHasJoint) {
      sqlite3_value* v = argv[arg++];
      if (sqlite3_value_type(v) == SQLITE_NULL) null_parameter = true;
      c->joint = sqlite3_value_dup(v);
      if (!c->joint) return SQLITE_NOMEM;
    }
    (void)argc;
    if (null_parameter) {
      c->eof = true;
      return SQLITE_OK;
    }
    return x_next(cur);
  });
}

int x_eof(sqlite3_vtab_cursor* cur) { return as_cursor(cur)->eof ? 1 : 0; }

int x_rowid(sqlite3_vtab_cursor* cur, sqlite3_int64* rowid) {
  *rowid = as_cursor(cur)->clip_id();
  return SQLITE_OK;
}

// The options that re-encode a decoded part of a stream as its own stream:
// lossless streams losslessly, others at the stream's step.
EncodeOptions reencode_options(const StreamInfo& info) {
  EncodeOptions o;
  o.codec = info.codec;
  o.mode = info.mode == CodingMode::kLossless ? CodingMode::kLossless : CodingMode::kStep;
  o.step = info.step;
  o.segment = info.segment_frames;
  if (info.codec == CodecId::kIkbp) o.lambda = info.lambda;
  return o;
}

// The frames [from, to] the cursor asks for, defaulting to the whole clip.
std::pair<int, int> frame_range(const LibraryCursor* c, const StreamInfo& info) {
  return {c->from.value_or(0), c->to.value_or(info.frames - 1)};
}

// The header and the chunks a decode at `level` of [from, to] needs.
StatusOr<PartialStream> read_for(LibraryCursor* c, int level, bool whole_range) {
  ClipStore& store = c->table()->store;
  const std::string what = c->what();
  MOTION_ASSIGN_OR_RETURN(PartialStream s, store.read_header(c->clip_id(), what));
  auto [from, to] = frame_range(c, s.info);
  if (whole_range) {
    from = 0;
    to = s.info.frames - 1;
  }
  MOTION_RETURN_IF_ERROR(store.read_chunks(c->clip_id(), needed_chunks(s.info, level, from, to), &s, what));
  return s;
}

Status at_clip(const LibraryCursor* c, const Status& s) { return Status(s.code(), c->what() + ": " + s.message()); }

// `clip`: the stream of the asked frames and level; the stored stream itself when that is all of it.
Status column_clip(LibraryCursor* c, sqlite3_context* ctx) {
  MOTION_ASSIGN_OR_RETURN(PartialStream s, read_for(c, c->level, false));
  const auto [from, to] = frame_range(c, s.info);
  const bool whole = from == 0 && to == s.info.frames - 1;
  if (whole && c->level == 0) {
    result_blob(ctx, s.bytes);
    return Status();
  }
  if (whole) {
    StatusOr<std::vector<std::uint8_t>> p = preview_stream(s.bytes.data(), s.bytes.size(), c->level);
    if (!p.ok()) return at_clip(c, p.status());
    result_blob(ctx, *p);
    return Status();
  }
  StatusOr<Clip> part = decode_stream_level(s.bytes.data(), s.bytes.size(), c->level, from, to);
  if (!part.ok()) return at_clip(c, part.status());
  StatusOr<std::vector<std::uint8_t>> p = encode_clip(*part, reencode_options(s.info));
  if (!p.ok()) return at_clip(c, p.status());
  result_blob(ctx, *p);
  return Status();
}

Status column_bvh(LibraryCursor* c, sqlite3_context* ctx) {
  MOTION_ASSIGN_OR_RETURN(PartialStream s, read_for(c, c->level, false));
  const auto [from, to] = frame_range(c, s.info);
  StatusOr<Clip> part = decode_stream_level(s.bytes.data(), s.bytes.size(), c->level, from, to);
  if (!part.ok()) return at_clip(c, part.status());
  result_text(ctx, format_bvh(*part));
  return Status();
}

Status column_trajectory(LibraryCursor* c, sqlite3_context* ctx) {
  if (!c->joint) {
    sqlite3_result_null(ctx);
    return Status();
  }
  ClipStore& store = c->table()->store;
  MOTION_ASSIGN_OR_RETURN(PartialStream s, store.read_header(c->clip_id(), c->what()));
  int node = -1;
  if (sqlite3_value_type(c->joint) == SQLITE_INTEGER) {
    const sqlite3_int64 n = sqlite3_value_int64(c->joint);
    if (n >= 0 && n < s.info.skeleton.node_count()) node = static_cast<int>(n);
  } else {
    const char* name = reinterpret_cast<const char*>(sqlite3_value_text(c->joint));
    node = s.info.skeleton.find(name ? name : "");
  }
  if (node < 0) {
    const char* shown = reinterpret_cast<const char*>(sqlite3_value_text(c->joint));
    return at_clip(c, Status(ErrorCode::kInvalidArgument, std::string("no joint named '") + (shown ? shown : "") + "'"));
  }
  const auto [from, to] = frame_range(c, s.info);
  StatusOr<TrajectoryReads> reads = trajectory_reads(s.bytes.data(), s.info.header_bytes, node, from, to);
  if (!reads.ok()) return at_clip(c, reads.status());
  MOTION_RETURN_IF_ERROR(reads->heads_only ? store.read_heads(c->clip_id(), reads->chunks, &s, c->what())
                                           : store.read_chunks(c->clip_id(), reads->chunks, &s, c->what()));
  StatusOr<std::vector<Eigen::Vector3d>> points = decode_trajectory(s.bytes.data(), s.bytes.size(), node, from, to);
  if (!points.ok()) return at_clip(c, points.status());
  JsonWriter j;
  j.begin_array();
  for (const Eigen::Vector3d& p : *points) j.begin_array().value(p.x()).value(p.y()).value(p.z()).end_array();
  j.end_array();
  result_text(ctx, j.str());
  return Status();
}

// The <table>_clip column behind a read-only hidden column.
ClipColumn fact_column(Hidden h) {
  switch (h) {
    case Hidden::kFrames: return kFrames;
    case Hidden::kFrameTime: return kFrameTime;
    case Hidden::kCodec: return kCodec;
    case Hidden::kMode: return kMode;
    case Hidden::kLevels: return kLevels;
    case Hidden::kBytes: return kBytes;
    default: return kHash;
  }
}

Status column_hidden(LibraryCursor* c, sqlite3_context* ctx, Hidden h) {
  switch (h) {
    case Hidden::kMotion: {
      MOTION_ASSIGN_OR_RETURN(PartialStream s, c->table()->store.read_all(c->clip_id(), c->what()));
      result_blob(ctx, s.bytes);
      return Status();
    }
    case Hidden::kClip: return column_clip(c, ctx);
    case Hidden::kBvh: return column_bvh(c, ctx);
    case Hidden::kTrajectory: return column_trajectory(c, ctx);
    case Hidden::kLevel: sqlite3_result_int(ctx, c->level); return Status();
    case Hidden::kFromFrame: sqlite3_result_int(ctx, c->from.value_or(0)); return Status();
    case Hidden::kToFrame: {
      if (c->to) {
        sqlite3_result_int(ctx, *c->to);
        return Status();
      }
      MOTION_ASSIGN_OR_RETURN(sqlite3_stmt * r, c->facts());
      sqlite3_result_int64(ctx, sqlite3_column_int64(r, kFrames) - 1);
      return Status();
    }
    case Hidden::kJoint:
      if (c->joint) {
        sqlite3_result_value(ctx, c->joint);
      } else {
        sqlite3_result_null(ctx);
      }
      return Status();
    default: {
      MOTION_ASSIGN_OR_RETURN(sqlite3_stmt * r, c->facts());
      sqlite3_result_value(ctx, sqlite3_column_value(r, fact_column(h)));
      return Status();
    }
  }
}

int x_column(sqlite3_vtab_cursor* cur, sqlite3_context* ctx, int col) {
  LibraryCursor* c = as_cursor(cur);
  const int users = c->table()->user_columns();
  if (col == 0) {
    sqlite3_result_value(ctx, sqlite3_column_value(c->rows, kName));
    return SQLITE_OK;
  }
  if (col <= users) {
    StatusOr<sqlite3_stmt*> r = c->facts();
    if (r.ok()) {
      sqlite3_result_value(ctx, sqlite3_column_value(*r, kFirstUser + col - 1));
    } else {
      result_status(ctx, r.status());
    }
    return SQLITE_OK;
  }
  // An UPDATE that leaves a stream column alone need not assemble it (xUpdate keeps it).
  if (sqlite3_vtab_nochange(ctx)) return SQLITE_OK;
  guarded(ctx, [&] {
    Status s = column_hidden(c, ctx, static_cast<Hidden>(col - 1 - users));
    if (!s.ok()) result_status(ctx, s);
  });
  return SQLITE_OK;
}

// ---- writes ----------------------------------------------------------------

// A clip's stream from the value an INSERT or UPDATE gives `motion`: a stream
// BLOB (checked: header, size, and a full decode, which verifies every chunk's
// checksum) or BVH text (parsed, and encoded with the table's options).
struct NewStream {
  std::vector<std::uint8_t> bytes;
  StreamInfo info;
  std::int64_t hash = 0;  // of the value's bytes
};

StatusOr<NewStream> stream_from_value(const LibraryTable* t, sqlite3_value* v, const std::string& what) {
  const int type = sqlite3_value_type(v);
  if (type != SQLITE_BLOB && type != SQLITE_TEXT) {
    return Status(ErrorCode::kInvalidArgument, what + ": motion takes BVH text or a motion stream BLOB");
  }
  const auto* data = static_cast<const std::uint8_t*>(type == SQLITE_BLOB ? sqlite3_value_blob(v) : sqlite3_value_text(v));
  const std::size_t size = static_cast<std::size_t>(sqlite3_value_bytes(v));
  NewStream out;
  out.hash = ::motion::library::content_hash_sql(data, size);
  if (type == SQLITE_BLOB && size >= 4 && std::memcmp(data, kStreamMagic, 4) == 0) {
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
  if (type == SQLITE_BLOB && std::memcmp(data, kStreamMagic, 4) == 0) {
    StatusOr<Clip> check = decode_stream(out.bytes.data(), out.bytes.size());
    if (!check.ok()) return Status(check.status().code(), what + ": " + check.status().message());
  }
  out.info = std::move(info).value();
  return out;
}

// Binds the stream facts of the <table>_clip columns hash..bytes at `first` (7 parameters).
void bind_stream_facts(sqlite3_stmt* s, int first, const NewStream& n, std::int64_t hash) {
  sqlite3_bind_int64(s, first, hash);
  sqlite3_bind_int(s, first + 1, n.info.frames);
  sqlite3_bind_double(s, first + 2, n.info.frame_time);
  sqlite3_bind_text(s, first + 3, codec_name(n.info.codec), -1, SQLITE_STATIC);
  sqlite3_bind_text(s, first + 4, mode_name(n.info.mode), -1, SQLITE_STATIC);
  sqlite3_bind_int(s, first + 5, n.info.levels);
  sqlite3_bind_int64(s, first + 6, static_cast<sqlite3_int64>(n.info.bytes));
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
      return Status(ErrorCode::kInvalidArgument, std::string("column '") +
                                                     library::hidden_column_name(static_cast<Hidden>(h)) +
                                                     "' is computed from the stream; leave it out of the INSERT");
    }
  }
  return Status();
}

Status insert_clip(LibraryTable* t, sqlite3_value* rowid, sqlite3_value** cols, sqlite3_int64* out_rowid) {
  if (sqlite3_value_type(cols[0]) == SQLITE_NULL) return Status(ErrorCode::kInvalidArgument, "a clip needs a name");
  const std::string name = value_text(cols[0]);
  MOTION_RETURN_IF_ERROR(check_computed_columns(t, cols));
  sqlite3_value* motion = cols[t->hidden_index(Hidden::kMotion)];
  if (sqlite3_value_type(motion) == SQLITE_NULL) {
    return Status(ErrorCode::kInvalidArgument, "clip '" + name +
                                                   "': motion is NULL; give BVH text or a motion stream BLOB");
  }
  if (sqlite3_value_type(rowid) != SQLITE_NULL) {
    const sqlite3_int64 id = sqlite3_value_int64(rowid);
    if (id < 1 || id > library::kMaxClipId) {
      return Status(ErrorCode::kLimit, "rowid " + std::to_string(id) + " is outside 1.." +
                                           std::to_string(library::kMaxClipId));
    }
  }
  MOTION_ASSIGN_OR_RETURN(NewStream n, stream_from_value(t, motion, "clip '" + name + "'"));
  sqlite3_value* given_hash = cols[t->hidden_index(Hidden::kHash)];
  const std::int64_t hash = sqlite3_value_type(given_hash) == SQLITE_NULL ? n.hash : sqlite3_value_int64(given_hash);
  std::string sql = "INSERT INTO " + t->clip_table() + "(id, name, hash, frames, frame_time, codec, mode, levels, bytes";
  std::string values = "?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9";
  for (int i = 0; i < t->user_columns(); ++i) {
    sql += ", c" + std::to_string(i);
    values += ", ?" + std::to_string(10 + i);
  }
  sql += ") VALUES(" + values + ")";
  Statement s;
  MOTION_RETURN_IF_ERROR(prepare(t, sql, &s));
  sqlite3_bind_value(s.s, 1, rowid);
  sqlite3_bind_value(s.s, 2, cols[0]);
  bind_stream_facts(s.s, 3, n, hash);
  for (int i = 0; i < t->user_columns(); ++i) sqlite3_bind_value(s.s, 10 + i, cols[1 + i]);
  MOTION_RETURN_IF_ERROR(step_clip_write(t, s.s, name));
  const sqlite3_int64 id = sqlite3_last_insert_rowid(t->db);
  // Any failure from here on is undone by SQLite's statement rollback.
  MOTION_RETURN_IF_ERROR(t->store.write_stream(id, n.bytes, n.info));
  *out_rowid = id;
  return Status();
}

// Compares an UPDATE's read-only columns with the stored facts (an
// assignment that changes one is an error); returns the stored hash.
StatusOr<std::int64_t> check_read_only(LibraryTable* t, sqlite3_int64 id, sqlite3_value** cols) {
  Statement s;
  MOTION_RETURN_IF_ERROR(prepare(t, "SELECT frames, frame_time, codec, mode, levels, bytes, hash FROM " + t->clip_table() +
                                        " WHERE id = ?1", &s));
  sqlite3_bind_int64(s.s, 1, id);
  if (sqlite3_step(s.s) != SQLITE_ROW) return Status(ErrorCode::kCorrupt, "no clip with rowid " + std::to_string(id));
  const Hidden facts[] = {Hidden::kFrames, Hidden::kFrameTime, Hidden::kCodec, Hidden::kMode, Hidden::kLevels, Hidden::kBytes};
  for (int i = 0; i < 6; ++i) {
    sqlite3_value* v = cols[t->hidden_index(facts[i])];
    if (sqlite3_value_nochange(v)) continue;
    sqlite3_value* stored = sqlite3_column_value(s.s, i);
    const bool same = sqlite3_value_type(v) == sqlite3_value_type(stored) && value_text(v) == value_text(stored);
    if (!same) {
      return Status(ErrorCode::kInvalidArgument, std::string("column '") +
                                                     library::hidden_column_name(facts[i]) +
                                                     "' is read-only (it comes from the stream; set motion instead)");
    }
  }
  return static_cast<std::int64_t>(sqlite3_column_int64(s.s, 6));
}

Status update_clip(LibraryTable* t, sqlite3_int64 old_id, sqlite3_value* new_rowid, sqlite3_value** cols) {
  if (sqlite3_value_type(cols[0]) == SQLITE_NULL) return Status(ErrorCode::kInvalidArgument, "a clip needs a name");
  const std::string name = value_text(cols[0]);
  const sqlite3_int64 new_id = sqlite3_value_int64(new_rowid);
  if (new_id < 1 || new_id > library::kMaxClipId) {
    return Status(ErrorCode::kLimit, "rowid " + std::to_string(new_id) + " is outside 1.." +
                                         std::to_string(library::kMaxClipId));
  }
  MOTION_ASSIGN_OR_RETURN(const std::int64_t old_hash, check_read_only(t, old_id, cols));
  sqlite3_value* motion = cols[t->hidden_index(Hidden::kMotion)];
  std::optional<NewStream> n;
  if (!sqlite3_value_nochange(motion)) {
    MOTION_ASSIGN_OR_RETURN(NewStream fresh, stream_from_value(t, motion, "clip '" + name + "'"));
    n = std::move(fresh);
  }
  sqlite3_value* hash = cols[t->hidden_index(Hidden::kHash)];
  // A new stream gets the hash of its value, unless the UPDATE sets a hash other than the old one.
  const bool hash_given = !sqlite3_value_nochange(hash) && sqlite3_value_type(hash) != SQLITE_NULL &&
                          (!n || sqlite3_value_int64(hash) != old_hash);
  std::string sql = "UPDATE " + t->clip_table() + " SET id = ?1, name = ?2";
  for (int i = 0; i < t->user_columns(); ++i) sql += ", c" + std::to_string(i) + " = ?" + std::to_string(10 + i);
  if (n) {
    sql += ", hash = ?3, frames = ?4, frame_time = ?5, codec = ?6, mode = ?7, levels = ?8, bytes = ?9";
  } else if (hash_given) {
    sql += ", hash = ?3";
  }
  sql += " WHERE id = ?" + std::to_string(10 + t->user_columns());
  Statement s;
  MOTION_RETURN_IF_ERROR(prepare(t, sql, &s));
  sqlite3_bind_int64(s.s, 1, new_id);
  sqlite3_bind_value(s.s, 2, cols[0]);
  if (n) bind_stream_facts(s.s, 3, *n, n->hash);
  if (hash_given) sqlite3_bind_int64(s.s, 3, sqlite3_value_int64(hash));
  for (int i = 0; i < t->user_columns(); ++i) sqlite3_bind_value(s.s, 10 + i, cols[1 + i]);
  sqlite3_bind_int64(s.s, 10 + t->user_columns(), old_id);
  MOTION_RETURN_IF_ERROR(step_clip_write(t, s.s, name));
  if (new_id != old_id) MOTION_RETURN_IF_ERROR(t->store.move_stream(old_id, new_id));
  if (n) {
    MOTION_RETURN_IF_ERROR(t->store.delete_stream(new_id));
    MOTION_RETURN_IF_ERROR(t->store.write_stream(new_id, n->bytes, n->info));
  }
  return Status();
}

Status delete_clip(LibraryTable* t, sqlite3_int64 id) {
  Statement s;
  MOTION_RETURN_IF_ERROR(prepare(t, "DELETE FROM " + t->clip_table() + " WHERE id = ?1", &s));
  sqlite3_bind_int64(s.s, 1, id);
  if (sqlite3_step(s.s) != SQLITE_DONE) return Status(ErrorCode::kIo, sqlite3_errmsg(t->db));
  return t->store.delete_stream(id);
}

int x_update(sqlite3_vtab* vt, int argc, sqlite3_value** argv, sqlite3_int64* rowid) {
  return guarded_vtab(vt, [&] {
    LibraryTable* t = as_table(vt);
    Status s;
    if (argc == 1) {
      s = delete_clip(t, sqlite3_value_int64(argv[0]));
    } else if (sqlite3_value_type(argv[0]) == SQLITE_NULL) {
      s = insert_clip(t, argv[1], argv + 2, rowid);
    } else {
      s = update_clip(t, sqlite3_value_int64(argv[0]), argv[1], argv + 2);
    }
    return s.ok() ? SQLITE_OK : fail(vt, t->db, s);
  });
}

sqlite3_module make_module() {
  sqlite3_module m{};
  m.iVersion = 3;
  m.xCreate = x_create;
  m.xConnect = x_connect;
  m.xBestIndex = x_best_index;
  m.xDisconnect = x_disconnect;
  m.xDestroy = x_destroy;
  m.xOpen = x_open;
  m.xClose = x_close;
  m.xFilter = x_filter;
  m.xNext = x_next;
  m.xEof = x_eof;
  m.xColumn = x_column;
  m.xRowid = x_rowid;
  m.xUpdate = x_update;
  m.xRename = x_rename;
  m.xShadowName = x_shadow_name;
  return m;
}

const sqlite3_module kLibraryModule = make_module();

}  // namespace

int register_library_module(sqlite3* db) {
  return sqlite3_create_module_v2(db, "motion_library", &kLibraryModule, nullptr, nullptr);
}

}  // namespace motion::sql
