// motion_nearest(library, clip, frame [, k [, exclude]]) -> (name, frame, distance)
//
//   SELECT name, frame, distance FROM motion_nearest('lib', 'walk', 40);            -- the 10 nearest poses
//   SELECT * FROM motion_nearest('lib', 'walk', 40, 5, 'clip');                      -- none of 'walk' itself
//   SELECT * FROM motion_nearest('lib', 'walk', 40, 5, 30);                          -- none within 30 frames of it
//   SELECT * FROM motion_nearest('lib', readfile('run.mot'), 12);                    -- a stream from outside
//
// The k frames of the library whose pose feature (pose_feature.h, docs/pose.md)
// is nearest to frame `frame` of `clip`, nearest first (ties by name, then
// frame); `distance` in skeleton heights. The hidden columns are library,
// clip, query_frame, k and exclude, in that order (each may also be given as
// `WHERE k = 5`). Also here: motion_effectors(motion), the JSON of which
// node plays which role.
#include <cstdio>
#include <string>

#include "held_rows_vtab.h"
#include "motion/codec.h"
#include "nearest_query.h"

namespace motion::sql {
namespace {

enum Column : int { kName = 0, kFrame, kDistance, kLibrary, kClip, kQueryFrame, kK, kExclude };
constexpr int kArgs = 5;
constexpr int kRequired = 3;
constexpr const char* kArgNames[kArgs] = {"library", "clip", "frame", "k", "exclude"};

struct NearestVtab : sqlite3_vtab {
  static constexpr const char* kSchema =
      "CREATE TABLE x(name TEXT, frame INTEGER, distance REAL, library HIDDEN, clip HIDDEN, query_frame HIDDEN, k "
      "HIDDEN, exclude HIDDEN)";
  static constexpr const char* kFunction = "motion_nearest";
  sqlite3* db = nullptr;
  nearest::Cache cache;  // the connection's features, kept between statements
};

struct NearestCursor : sqlite3_vtab_cursor {
  nearest::Result result;
  std::size_t row = 0;
  HeldArgs<kArgs> args;
  std::size_t count() const { return result.hits.size(); }
};

// idxNum: bit a set when argument a is given; argv holds the given ones in argument order.
int x_best_index(sqlite3_vtab* vt, sqlite3_index_info* info) {
  int given[kArgs] = {-1, -1, -1, -1, -1};
  bool unusable[kArgs] = {};
  for (int i = 0; i < info->nConstraint; ++i) {
    const auto& c = info->aConstraint[i];
    if (c.iColumn < kLibrary || c.op != SQLITE_INDEX_CONSTRAINT_EQ) continue;
    const int a = c.iColumn - kLibrary;
    if (!c.usable) {
      unusable[a] = true;
    } else if (given[a] < 0) {
      given[a] = i;
    }
  }
  int mask = 0;
  int next = 1;
  for (int a = 0; a < kArgs; ++a) {
    if (given[a] < 0) {
      if (unusable[a]) return SQLITE_CONSTRAINT;
      if (a >= kRequired) continue;
      sqlite3_free(vt->zErrMsg);
      vt->zErrMsg = sqlite3_mprintf(
          "motion: motion_nearest: missing argument %s (call it as motion_nearest(library, clip, frame [, k [, "
          "exclude]]))",
          kArgNames[a]);
      return SQLITE_ERROR;
    }
    mask |= 1 << a;
    info->aConstraintUsage[given[a]].argvIndex = next++;
    info->aConstraintUsage[given[a]].omit = 1;
  }
  // Rows come nearest first: ORDER BY distance (then name, frame) needs no sort.
  bool ordered = info->nOrderBy > 0;
  const int order_cols[] = {kDistance, kName, kFrame};
  for (int i = 0; i < info->nOrderBy && ordered; ++i) {
    ordered = i < 3 && info->aOrderBy[i].iColumn == order_cols[i] && !info->aOrderBy[i].desc;
  }
  info->orderByConsumed = ordered ? 1 : 0;
  info->idxNum = mask;
  info->estimatedCost = 1e5;
  info->estimatedRows = nearest::kDefaultK;
  return SQLITE_OK;
}

int x_filter(sqlite3_vtab_cursor* cur, int mask, const char*, int argc, sqlite3_value** argv) {
  auto* c = static_cast<NearestCursor*>(cur);
  auto* t = static_cast<NearestVtab*>(cur->pVtab);
  return guarded_vtab(cur->pVtab, t->db, [&]() -> int {
    c->result = nearest::Result();
    c->row = 0;
    c->args.clear();
    int next = 0;
    for (int a = 0; a < kArgs; ++a) {
      if (!(mask & (1 << a)) || next >= argc) continue;
      if (c->args.keep(a, argv[next++]) != SQLITE_OK) return SQLITE_NOMEM;
    }
    if (!c->args[0] || !c->args[1] || !c->args[2]) return SQLITE_OK;
    StatusOr<nearest::Result> r =
        nearest::nearest(t->db, &t->cache, c->args[0], c->args[1], c->args[2], c->args[3], c->args[4]);
    if (!r.ok()) return vtab_status(cur->pVtab, r.status());
    c->result = std::move(r).value();
    return SQLITE_OK;
  });
}

int x_column(sqlite3_vtab_cursor* cur, sqlite3_context* ctx, int col) {
  const auto* c = static_cast<NearestCursor*>(cur);
  const nearest::Hit& h = c->result.hits[c->row];
  switch (col) {
    case kName: {
      const std::string& n = c->result.features->clips[h.clip].name;
      sqlite3_result_text(ctx, n.c_str(), static_cast<int>(n.size()), SQLITE_TRANSIENT);
      break;
    }
    case kFrame: sqlite3_result_int(ctx, h.frame); break;
    case kDistance: sqlite3_result_double(ctx, pose::reported_distance(h.squared)); break;
    default:
      if (c->args[col - kLibrary]) {
        sqlite3_result_value(ctx, c->args[col - kLibrary]);
      } else if (col == kK) {
        sqlite3_result_int(ctx, nearest::kDefaultK);
      }
      break;
  }
  return SQLITE_OK;
}

int x_rowid(sqlite3_vtab_cursor* cur, sqlite3_int64* rowid) {
  *rowid = static_cast<sqlite3_int64>(static_cast<NearestCursor*>(cur)->row) + 1;
  return SQLITE_OK;
}

const sqlite3_module kModule = held_rows_module<NearestVtab, NearestCursor>(x_best_index, x_filter, x_column, x_rowid);

// motion_effectors(motion): {"root": "Hips", "head": "Head_end", ...}, or an error saying why a skeleton has none.
void effectors_func(sqlite3_context* ctx, int, sqlite3_value** argv) {
  guarded(ctx, [&] {
    StatusOr<Bytes> b = stream_arg(argv[0], "motion_effectors: motion");
    if (!b.ok()) return result_status(ctx, b.status());
    StatusOr<Clip> clip = decode_stream(b->data, b->size);
    if (!clip.ok()) return result_status(ctx, clip.status());
    StatusOr<pose::Roles> r = pose::find_roles(*clip);
    if (!r.ok()) {
      return result_status(ctx, Status(r.status().code(), "motion_effectors: " + r.status().message()));
    }
    auto quoted = [&](int node) {
      std::string q = "\"";
      for (char ch : clip->skeleton.nodes[static_cast<std::size_t>(node)].name) {
        if (ch == '"' || ch == '\\') q += '\\';
        q += ch;
      }
      return q + "\"";
    };
    std::string json = "{\"root\":" + quoted(r->root);
    for (int e = 0; e < pose::kEffectors; ++e) {
      json += std::string(",\"") + pose::role_name(e) + "\":" + quoted(r->effector[static_cast<std::size_t>(e)]);
    }
    char height[64];
    std::snprintf(height, sizeof height, ",\"height\":%.17g}", r->height);
    result_text(ctx, json + height);
  });
}

}  // namespace

int register_nearest_function(sqlite3* db) {
  const int rc = sqlite3_create_module_v2(db, "motion_nearest", &kModule, nullptr, nullptr);
  if (rc != SQLITE_OK) return rc;
  return sqlite3_create_function_v2(db, "motion_effectors", 1, SQLITE_UTF8 | SQLITE_DETERMINISTIC, nullptr,
                                    effectors_func, nullptr, nullptr, nullptr);
}

}  // namespace motion::sql
