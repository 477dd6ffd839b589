#include "search_plan.h"

#include <algorithm>
#include <cstdint>

namespace motion::sql::search {
namespace {

constexpr std::int64_t kExact = std::int64_t{1} << 53;

// `v` as a double equal to it, or nothing.
std::optional<double> number(sqlite3_value* v) {
  const int type = sqlite3_value_numeric_type(v);
  if (type == SQLITE_FLOAT) {
    const double d = sqlite3_value_double(v);
    if (std::isnan(d)) return std::nullopt;
    return d;
  }
  if (type == SQLITE_INTEGER) {
    const sqlite3_int64 i = sqlite3_value_int64(v);
    if (i > kExact || i < -kExact) return std::nullopt;
    return static_cast<double>(i);
  }
  return std::nullopt;
}

void raise_lo(Bound* b, double v, bool open) {
  if (v > b->lo || (v == b->lo && open)) {
    b->lo = v;
    b->lo_open = open;
  }
}

void lower_hi(Bound* b, double v, bool open) {
  if (v < b->hi || (v == b->hi && open)) {
    b->hi = v;
    b->hi_open = open;
  }
}

}  // namespace

void narrow(Bounds* b, int column, int op, sqlite3_value* value) {
  if (column == kName) {
    if (op != SQLITE_INDEX_CONSTRAINT_EQ || sqlite3_value_type(value) != SQLITE_TEXT) return;
    const std::string name(reinterpret_cast<const char*>(sqlite3_value_text(value)),
                           static_cast<std::size_t>(sqlite3_value_bytes(value)));
    if (b->name && *b->name != name) b->empty = true;
    b->name = name;
    return;
  }
  if (column < kFrame || column > kZ) return;
  const std::optional<double> v = number(value);
  if (!v) return;
  Bound* c = &b->col[column];
  switch (op) {
    case SQLITE_INDEX_CONSTRAINT_EQ:
      raise_lo(c, *v, false);
      lower_hi(c, *v, false);
      break;
    case SQLITE_INDEX_CONSTRAINT_GT: raise_lo(c, *v, true); break;
    case SQLITE_INDEX_CONSTRAINT_GE: raise_lo(c, *v, false); break;
    case SQLITE_INDEX_CONSTRAINT_LT: lower_hi(c, *v, true); break;
    case SQLITE_INDEX_CONSTRAINT_LE: lower_hi(c, *v, false); break;
    default: break;
  }
}

}  // namespace motion::sql::search
