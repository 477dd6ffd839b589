// motion_library's query planning: xBestIndex picks one lookup (rowid, else
// name, else hash) and binds the parameters level, from_frame, to_frame,
// joint and layer; idxNum says which (IndexBits, library_vtab.h).
#include "library_vtab.h"

namespace motion::sql::library {
namespace {

// The slots of x_best_index are the bits of idxNum.
static_assert(kByRowid == 1 << 0 && kByName == 1 << 1 && kByHash == 1 << 2 && kHasLevel == 1 << 3 &&
              kHasFrom == 1 << 4 && kHasTo == 1 << 5 && kHasJoint == 1 << 6 && kHasLayer == 1 << 7);

constexpr int kSlots = 8;

int x_best_index(sqlite3_vtab* vt, sqlite3_index_info* info) {
  LibraryTable* t = as_table(vt);
  // Slots in idxNum bit order: rowid, name, hash, level, from_frame, to_frame, joint, layer.
  const int columns[kSlots] = {-1,
                               0,
                               t->hidden_index(Hidden::kHash),
                               t->hidden_index(Hidden::kLevel),
                               t->hidden_index(Hidden::kFromFrame),
                               t->hidden_index(Hidden::kToFrame),
                               t->hidden_index(Hidden::kJoint),
                               t->hidden_index(Hidden::kLayer)};
  int chosen[kSlots] = {-1, -1, -1, -1, -1, -1, -1, -1};
  bool unusable[kSlots] = {};
  for (int i = 0; i < info->nConstraint; ++i) {
    const auto& c = info->aConstraint[i];
    if (c.op != SQLITE_INDEX_CONSTRAINT_EQ) continue;
    for (int slot = 0; slot < kSlots; ++slot) {
      if (c.iColumn != columns[slot]) continue;
      if (!c.usable) {
        unusable[slot] = true;
      } else if (chosen[slot] < 0) {
        chosen[slot] = i;
      }
    }
  }
  // A parameter whose value is not available yet: make the planner find an order where it is.
  for (int slot = 3; slot < kSlots; ++slot) {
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
  for (int slot = 3; slot < kSlots; ++slot) {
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

}  // namespace

void add_plan_methods(sqlite3_module* m) { m->xBestIndex = x_best_index; }

}  // namespace motion::sql::library
