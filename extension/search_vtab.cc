// motion_search(library, joint) -> (name, frame, x, y, z)
//
//   SELECT name, frame, y FROM motion_search('lib', 'Hand_R') WHERE y > 170;
//   SELECT a.name, a.frame FROM motion_search('lib', 'Hand_R') a
//     JOIN motion_search('lib', 'Head') b ON b.name = a.name AND b.frame = a.frame WHERE a.y > b.y;
//
// The world positions of one node (a joint, an End Site as <joint>_end, or a
// node index) in every clip of a motion_library table, as its trajectory
// column gives them. xBestIndex hands every usable constraint on name (=),
// frame, x, y and z (=, <, <=, >, >=; BETWEEN is two of them) to xFilter,
// which asks the library's spatial index (library_boxes.h) for the blocks
// whose boxes can match and decodes only those; SQLite still checks each row.
// Rows come by clip rowid, then frame; a rowid is clip x 2^31 + frame.
#include <memory>
#include <string>
#include <vector>

#include "held_rows_vtab.h"
#include "search_rows.h"

namespace motion::sql {
namespace {

using search::Bounds;
using search::kColumns;
using search::kFrame;
using search::kJoint;
using search::kLibrary;
using search::kName;
using search::kZ;

constexpr const char* kUsage = "motion_search(library, joint)";
constexpr int kMaxConstraints = 16;

struct SearchVtab : sqlite3_vtab {
  static constexpr const char* kSchema =
      "CREATE TABLE x(name TEXT, frame INTEGER, x REAL, y REAL, z REAL, library HIDDEN, joint HIDDEN)";
  static constexpr const char* kFunction = "motion_search";
  sqlite3* db = nullptr;
};

struct SearchCursor : sqlite3_vtab_cursor {
  search::SearchResult result;
  search::SearchCache cache;
  std::size_t row = 0;
  HeldArgs<2> args;  // library, joint, for reads of those columns
  std::size_t count() const { return result.rows.size(); }
};

bool usable_op(int column, unsigned char op) {
  if (column == kName) return op == SQLITE_INDEX_CONSTRAINT_EQ;
  return op == SQLITE_INDEX_CONSTRAINT_EQ || op == SQLITE_INDEX_CONSTRAINT_GT || op == SQLITE_INDEX_CONSTRAINT_GE ||
         op == SQLITE_INDEX_CONSTRAINT_LT || op == SQLITE_INDEX_CONSTRAINT_LE;
}

// idxNum: bit 0 library given, bit 1 joint given. idxStr: per further
// argument, its column and its operator as two characters.
int x_best_index(sqlite3_vtab* vt, sqlite3_index_info* info) {
  int arg_constraint[2] = {-1, -1};
  bool unusable[2] = {false, false};
  for (int i = 0; i < info->nConstraint; ++i) {
    const auto& c = info->aConstraint[i];
    if ((c.iColumn != kLibrary && c.iColumn != kJoint) || c.op != SQLITE_INDEX_CONSTRAINT_EQ) continue;
    const int a = c.iColumn - kLibrary;
    if (!c.usable) {
      unusable[a] = true;
    } else if (arg_constraint[a] < 0) {
      arg_constraint[a] = i;
    }
  }
  for (int a = 0; a < 2; ++a) {
    if (arg_constraint[a] >= 0) continue;
    if (unusable[a] || (info->colUsed >> (kLibrary + a) & 1u) != 0) return SQLITE_CONSTRAINT;
    sqlite3_free(vt->zErrMsg);
    vt->zErrMsg = sqlite3_mprintf("motion: motion_search: missing argument %s (call it as %s)",
                                  a == 0 ? "library" : "joint", kUsage);
    return SQLITE_ERROR;
  }
  int next = 1;
  for (int a = 0; a < 2; ++a) {
    info->aConstraintUsage[arg_constraint[a]].argvIndex = next++;
    info->aConstraintUsage[arg_constraint[a]].omit = 1;
  }
  std::string plan;
  double cost = 1e7;
  for (int i = 0; i < info->nConstraint && next - 3 < kMaxConstraints; ++i) {
    const auto& c = info->aConstraint[i];
    if (!c.usable || c.iColumn < kName || c.iColumn > kZ || !usable_op(c.iColumn, c.op)) continue;
    info->aConstraintUsage[i].argvIndex = next++;  // not omitted: SQLite checks the rows too
    plan += static_cast<char>('0' + c.iColumn);
    plan += static_cast<char>(c.op);
    cost /= c.iColumn == kName ? 1000.0 : c.op == SQLITE_INDEX_CONSTRAINT_EQ ? 100.0 : 3.0;
  }
  info->idxNum = 3;
  info->idxStr = sqlite3_mprintf("%s", plan.c_str());
  if (!info->idxStr) return SQLITE_NOMEM;
  info->needToFreeIdxStr = 1;
  info->estimatedCost = cost;
  info->estimatedRows = static_cast<sqlite3_int64>(cost / 10) + 1;
  return SQLITE_OK;
}

int x_filter(sqlite3_vtab_cursor* cur, int, const char* idx_str, int argc, sqlite3_value** argv) {
  auto* c = static_cast<SearchCursor*>(cur);
  auto* t = static_cast<SearchVtab*>(cur->pVtab);
  return guarded_vtab(cur->pVtab, t->db, [&]() -> int {
    c->result = search::SearchResult();
    c->row = 0;
    c->args.clear();
    if (argc < 2) return SQLITE_OK;
    for (int a = 0; a < 2; ++a) {
      if (c->args.keep(a, argv[a]) != SQLITE_OK) return SQLITE_NOMEM;
    }
    Bounds bounds;
    const std::string plan = idx_str ? idx_str : "";
    for (std::size_t k = 0; k + 1 < plan.size() && 2 + static_cast<int>(k / 2) < argc; k += 2) {
      search::narrow(&bounds, plan[k] - '0', static_cast<unsigned char>(plan[k + 1]), argv[2 + k / 2]);
    }
    StatusOr<search::SearchResult> r = search::search(t->db, argv[0], argv[1], bounds, &c->cache);
    if (!r.ok()) return vtab_status(cur->pVtab, r.status());
    c->result = std::move(r).value();
    return SQLITE_OK;
  });
}

int x_column(sqlite3_vtab_cursor* cur, sqlite3_context* ctx, int col) {
  const auto* c = static_cast<SearchCursor*>(cur);
  const search::Row& r = c->result.rows[c->row];
  switch (col) {
    case kName: {
      const std::string& n = c->result.names[static_cast<std::size_t>(r.name)];
      sqlite3_result_text(ctx, n.c_str(), static_cast<int>(n.size()), SQLITE_TRANSIENT);
      break;
    }
    case kFrame: sqlite3_result_int(ctx, r.frame); break;
    case kLibrary:
    case kJoint: sqlite3_result_value(ctx, c->args[col - kLibrary]); break;
    default: sqlite3_result_double(ctx, r.p[col - search::kX]); break;
  }
  return SQLITE_OK;
}

int x_rowid(sqlite3_vtab_cursor* cur, sqlite3_int64* rowid) {
  const auto* c = static_cast<SearchCursor*>(cur);
  const search::Row& r = c->result.rows[c->row];
  *rowid = (r.clip << 31) | r.frame;
  return SQLITE_OK;
}

const sqlite3_module kModule = held_rows_module<SearchVtab, SearchCursor>(x_best_index, x_filter, x_column, x_rowid);

}  // namespace

int register_search_function(sqlite3* db) {
  return sqlite3_create_module_v2(db, "motion_search", &kModule, nullptr, nullptr);
}

}  // namespace motion::sql
