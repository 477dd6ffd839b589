// Internal to the extension: the cursor boilerplate of a virtual table whose
// xFilter computes all its rows at once and keeps them in the cursor
// (motion_search, motion_nearest). The table functions of table_function.h
// have their own machinery (their arguments are generic, their rows come from
// one decoded stream); these two have their own xBestIndex and xFilter and
// share only what is here: connect, disconnect, open, close, next, eof and the
// copies of the arguments kept for reads of the hidden columns.
//
// `Vtab` derives from sqlite3_vtab with a member `sqlite3* db` and static
// `kSchema` (the CREATE TABLE given to sqlite3_declare_vtab) and `kFunction`
// (its name, for messages). `Cursor` derives from sqlite3_vtab_cursor with
// members `std::size_t row` and `std::size_t count() const`.
#pragma once

#include <cstddef>
#include <new>

#include "sql_support.h"

namespace motion::sql {

// Copies of the arguments of one xFilter call, for reads of their columns.
template <int N>
struct HeldArgs {
  sqlite3_value* values[N] = {};
  HeldArgs() = default;
  HeldArgs(const HeldArgs&) = delete;
  HeldArgs& operator=(const HeldArgs&) = delete;
  ~HeldArgs() { clear(); }
  void clear() {
    for (sqlite3_value*& v : values) {
      sqlite3_value_free(v);
      v = nullptr;
    }
  }
  // Keeps a copy of `v` as argument `a`; SQLITE_NOMEM when it cannot.
  int keep(int a, sqlite3_value* v) {
    values[a] = sqlite3_value_dup(v);
    return values[a] ? SQLITE_OK : SQLITE_NOMEM;
  }
  sqlite3_value* operator[](int a) const { return values[a]; }
};

namespace held_rows {

template <class Vtab>
int x_connect(sqlite3* db, void*, int, const char* const*, sqlite3_vtab** out, char** err) {
  const int rc = sqlite3_declare_vtab(db, Vtab::kSchema);
  if (rc != SQLITE_OK) {
    *err = sqlite3_mprintf("motion: %s: cannot declare its columns", Vtab::kFunction);
    return rc;
  }
  auto* t = new (std::nothrow) Vtab();
  if (!t) return SQLITE_NOMEM;
  t->db = db;
  *out = t;
  return SQLITE_OK;
}

template <class Vtab>
int x_disconnect(sqlite3_vtab* vt) {
  delete static_cast<Vtab*>(vt);
  return SQLITE_OK;
}

template <class Cursor>
int x_open(sqlite3_vtab*, sqlite3_vtab_cursor** out) {
  auto* c = new (std::nothrow) Cursor();
  if (!c) return SQLITE_NOMEM;
  *out = c;
  return SQLITE_OK;
}

template <class Cursor>
int x_close(sqlite3_vtab_cursor* cur) {
  delete static_cast<Cursor*>(cur);
  return SQLITE_OK;
}

template <class Cursor>
int x_next(sqlite3_vtab_cursor* cur) {
  ++static_cast<Cursor*>(cur)->row;
  return SQLITE_OK;
}

template <class Cursor>
int x_eof(sqlite3_vtab_cursor* cur) {
  const auto* c = static_cast<const Cursor*>(cur);
  return c->row >= c->count() ? 1 : 0;
}

}  // namespace held_rows

// The module of such a table, given its own xBestIndex, xFilter, xColumn and xRowid.
template <class Vtab, class Cursor>
sqlite3_module held_rows_module(int (*best_index)(sqlite3_vtab*, sqlite3_index_info*),
                                int (*filter)(sqlite3_vtab_cursor*, int, const char*, int, sqlite3_value**),
                                int (*column)(sqlite3_vtab_cursor*, sqlite3_context*, int),
                                int (*rowid)(sqlite3_vtab_cursor*, sqlite3_int64*)) {
  sqlite3_module m{};
  m.xConnect = held_rows::x_connect<Vtab>;
  m.xBestIndex = best_index;
  m.xDisconnect = held_rows::x_disconnect<Vtab>;
  m.xOpen = held_rows::x_open<Cursor>;
  m.xClose = held_rows::x_close<Cursor>;
  m.xFilter = filter;
  m.xNext = held_rows::x_next<Cursor>;
  m.xEof = held_rows::x_eof<Cursor>;
  m.xColumn = column;
  m.xRowid = rowid;
  return m;
}

}  // namespace motion::sql
