// Internal to motion_search (search_vtab.cc): the constraints a query puts on
// its columns name, frame, x, y and z, as bounds. Each is conservative: a row
// outside them fails the constraint, so the search may skip it; SQLite checks
// every row it is given as well (no constraint is omitted).
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include "sql_support.h"

namespace motion::sql::search {

enum Column : int { kName = 0, kFrame, kX, kY, kZ, kLibrary, kJoint, kColumns };

// One bound of a column: v >= lo (v > lo when lo_open), v <= hi (v < hi when hi_open).
struct Bound {
  double lo = -HUGE_VAL;
  double hi = HUGE_VAL;
  bool lo_open = false;
  bool hi_open = false;
  bool holds(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
};

struct Bounds {
  Bound col[kColumns];  // kFrame, kX, kY, kZ
  std::optional<std::string> name;
  bool empty = false;  // no row can meet them (two different names)
};

// Narrows `b` by `column OP value` (op: SQLITE_INDEX_CONSTRAINT_EQ, GT, GE,
// LT, LE); values that are not numbers (or integers beyond 2^53) narrow nothing.
void narrow(Bounds* b, int column, int op, sqlite3_value* value);

}  // namespace motion::sql::search
