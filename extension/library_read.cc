// motion_library's read path: a cursor over <table>_clip rows (xFilter by the
// idxNum of library_plan.cc), and each column from the rows it needs: the
// stream header, then only the chunks the codec asks for (needed_chunks,
// trajectory_reads), fetched by ClipStore.
#include <cstdint>
#include <new>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "library_vtab.h"
#include "motion/bvh.h"
#include "motion/bvh_precision.h"
#include "motion/json_writer.h"
#include "motion/kinematics.h"
#include "motion/transcode.h"

namespace motion::sql::library {
namespace {

// Columns of the cursor's SELECT on <table>_clip.
enum ClipColumn { kId = 0, kName, kHash, kFrames, kFrameTime, kCodec, kMode, kLevels, kBytes, kDigest, kFirstUser };

// The columns of the cursor's SELECT on <table>_clip (kId, kName, ...): the
// digest as NULL in tables made before it.
StatusOr<std::string> clip_columns(LibraryTable* t) {
  MOTION_ASSIGN_OR_RETURN(const bool digest, t->has_digest());
  std::string cols =
      std::string("id, name, hash, frames, frame_time, codec, mode, levels, bytes, ") + (digest ? "digest" : "NULL");
  for (int i = 0; i < t->user_columns(); ++i) cols += ", c" + std::to_string(i);
  return cols;
}

struct LibraryCursor {
  sqlite3_vtab_cursor base;  // first
  sqlite3_stmt* rows = nullptr;
  bool eof = true;
  int level = 0;
  int layer = kFullQuality;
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
    if (!details) {
      MOTION_ASSIGN_OR_RETURN(const std::string columns, clip_columns(t));
      const std::string sql = "SELECT " + columns + " FROM " + t->clip_table() + " WHERE id = ?1";
      if (sqlite3_prepare_v2(t->db, sql.c_str(), -1, &details, nullptr) != SQLITE_OK) {
        return Status(ErrorCode::kIo, sqlite3_errmsg(t->db));
      }
    }
    sqlite3_reset(details);
    sqlite3_bind_int64(details, 1, clip_id());
    if (sqlite3_step(details) != SQLITE_ROW) return Status(ErrorCode::kIo, what() + ": " + sqlite3_errmsg(t->db));
    details_id = clip_id();
    return details;
  }
  // What this clip's row says of its stream: every read checks its rows against it.
  StatusOr<ClipBinding> binding() {
    MOTION_ASSIGN_OR_RETURN(sqlite3_stmt * r, facts());
    MOTION_ASSIGN_OR_RETURN(const bool digest, table()->has_digest());
    return read_binding(r, kFrames, digest, what());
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
    layer = kFullQuality;
    from.reset();
    to.reset();
  }
};

LibraryCursor* as_cursor(sqlite3_vtab_cursor* c) { return reinterpret_cast<LibraryCursor*>(c); }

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

// A frame or level parameter: an integer, 0 or more.
StatusOr<int> int_parameter(sqlite3_value* v, const char* column) {
  MOTION_ASSIGN_OR_RETURN(const int x, int_arg(v, column));
  if (x < 0) {
    return Status(ErrorCode::kInvalidArgument, std::string(column) + " must be 0 or more, not " + std::to_string(x));
  }
  return x;
}

int x_filter(sqlite3_vtab_cursor* cur, int idx_num, const char*, int argc, sqlite3_value** argv) {
  return guarded_vtab(cur->pVtab, as_table(cur->pVtab)->db, [&] {
    LibraryCursor* c = as_cursor(cur);
    LibraryTable* t = c->table();
    c->reset();
    t->store.begin_reads();
    c->id_and_name_only = (idx_num & kByName) != 0;
    StatusOr<std::string> columns = c->id_and_name_only ? StatusOr<std::string>("id, name") : clip_columns(t);
    if (!columns.ok()) return fail(cur->pVtab, t->db, columns.status());
    std::string sql = "SELECT " + *columns + " FROM " + t->clip_table();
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
    if (idx_num & kHasLayer) {
      sqlite3_value* v = argv[arg++];
      if (sqlite3_value_type(v) == SQLITE_NULL) {
        null_parameter = true;
      } else {
        StatusOr<int> x = int_parameter(v, "layer");
        if (!x.ok()) return fail(cur->pVtab, t->db, x.status());
        c->layer = *x;
      }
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

// The frames [from, to] the cursor asks for, defaulting to the whole clip.
std::pair<int, int> frame_range(const LibraryCursor* c, const StreamInfo& info) {
  return {c->from.value_or(0), c->to.value_or(info.frames - 1)};
}

// The clip's header row, checked against its clip row (library_binding.h).
StatusOr<PartialStream> read_header(LibraryCursor* c) {
  MOTION_ASSIGN_OR_RETURN(ClipBinding binding, c->binding());
  return c->table()->store.read_header(c->clip_id(), std::move(binding));
}

// The header and the chunks a decode at the cursor's level of its frames needs.
StatusOr<PartialStream> read_for(LibraryCursor* c) {
  MOTION_ASSIGN_OR_RETURN(PartialStream s, read_header(c));
  const auto [from, to] = frame_range(c, s.info);
  MOTION_RETURN_IF_ERROR(
      c->table()->store.read_chunks(c->clip_id(), needed_chunks(s.info, c->level, from, to, c->layer), &s));
  return s;
}

Status at_clip(const LibraryCursor* c, const Status& s) { return Status(s.code(), c->what() + ": " + s.message()); }

// `clip`: the stream of the asked frames and level (encode_part: the stored
// stream itself when that is all of it).
Status column_clip(LibraryCursor* c, sqlite3_context* ctx) {
  MOTION_ASSIGN_OR_RETURN(PartialStream s, read_for(c));
  const auto [from, to] = frame_range(c, s.info);
  StatusOr<std::vector<std::uint8_t>> p = encode_part(s.bytes.data(), s.bytes.size(), c->level, from, to, c->layer);
  if (!p.ok()) return at_clip(c, p.status());
  result_blob(ctx, *p);
  return Status();
}

Status column_bvh(LibraryCursor* c, sqlite3_context* ctx) {
  MOTION_ASSIGN_OR_RETURN(PartialStream s, read_for(c));
  const auto [from, to] = frame_range(c, s.info);
  StatusOr<Clip> part = decode_stream_level(s.bytes.data(), s.bytes.size(), c->level, from, to, c->layer);
  if (!part.ok()) return at_clip(c, part.status());
  result_text(ctx, format_bvh(*part, stream_precision(s.info, *part)));
  return Status();
}

Status column_trajectory(LibraryCursor* c, sqlite3_context* ctx) {
  if (!c->joint) {
    sqlite3_result_null(ctx);
    return Status();
  }
  ClipStore& store = c->table()->store;
  MOTION_ASSIGN_OR_RETURN(PartialStream s, read_header(c));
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
    return at_clip(c,
                   Status(ErrorCode::kInvalidArgument, std::string("no joint named '") + (shown ? shown : "") + "'"));
  }
  const auto [from, to] = frame_range(c, s.info);
  std::vector<Eigen::Vector3d> points;
  if (c->layer != kFullQuality && c->layer < s.info.layers - 1) {
    // A quality layer below the last (docs/format.md 15.3): forward kinematics
    // of the full-rate decode at that layer, from its layers' chunks alone.
    MOTION_RETURN_IF_ERROR(store.read_chunks(c->clip_id(), needed_chunks(s.info, 0, from, to, c->layer), &s));
    StatusOr<Clip> part = decode_stream_level(s.bytes.data(), s.bytes.size(), 0, from, to, c->layer);
    if (!part.ok()) return at_clip(c, part.status());
    std::vector<Transform> world;
    for (int f = 0; f < part->frames; ++f) {
      world_transforms(part->skeleton, part->frame(f), part->position_rule, &world);
      points.push_back(world[static_cast<std::size_t>(node)].translation);
    }
  } else {
    StatusOr<TrajectoryReads> reads = trajectory_reads(s.bytes.data(), s.info.header_bytes, node, from, to);
    if (!reads.ok()) return at_clip(c, reads.status());
    // The heads alone when the clip row's digest binds each to this clip; in a
    // table made before the digest, whole chunks, which their CRCs in the header bind.
    const bool heads_alone = reads->heads_only && s.binding.digest;
    MOTION_RETURN_IF_ERROR(heads_alone ? store.read_heads(c->clip_id(), reads->chunks, &s)
                                       : store.read_chunks(c->clip_id(), reads->chunks, &s));
    StatusOr<std::vector<Eigen::Vector3d>> tip = decode_trajectory(s.bytes.data(), s.bytes.size(), node, from, to);
    if (!tip.ok()) return at_clip(c, tip.status());
    points = std::move(tip).value();
  }
  JsonWriter j;
  j.begin_array();
  for (const Eigen::Vector3d& p : points) j.begin_array().value(p.x()).value(p.y()).value(p.z()).end_array();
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
      MOTION_ASSIGN_OR_RETURN(PartialStream s, read_header(c));
      MOTION_RETURN_IF_ERROR(c->table()->store.read_chunks(c->clip_id(), all_chunks(s.info), &s));
      result_blob(ctx, s.bytes);
      return Status();
    }
    case Hidden::kClip: return column_clip(c, ctx);
    case Hidden::kBvh: return column_bvh(c, ctx);
    case Hidden::kTrajectory: return column_trajectory(c, ctx);
    case Hidden::kLevel: sqlite3_result_int(ctx, c->level); return Status();
    case Hidden::kLayer:
      if (c->layer == kFullQuality) {
        sqlite3_result_null(ctx);
      } else {
        sqlite3_result_int(ctx, c->layer);
      }
      return Status();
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
  // The command column (INSERT INTO T(T) VALUES('rebuild')) reads as NULL.
  if (col - 1 - users >= static_cast<int>(Hidden::kCount)) return SQLITE_OK;
  // An UPDATE that leaves a stream column alone need not assemble it (xUpdate keeps it).
  if (sqlite3_vtab_nochange(ctx)) return SQLITE_OK;
  guarded(ctx, [&] {
    Status s = column_hidden(c, ctx, static_cast<Hidden>(col - 1 - users));
    if (!s.ok()) result_status(ctx, s);
  });
  return SQLITE_OK;
}

}  // namespace

void add_read_methods(sqlite3_module* m) {
  m->xOpen = x_open;
  m->xClose = x_close;
  m->xFilter = x_filter;
  m->xNext = x_next;
  m->xEof = x_eof;
  m->xColumn = x_column;
  m->xRowid = x_rowid;
}

}  // namespace motion::sql::library
