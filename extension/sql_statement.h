// Internal to the extension: a prepared statement finalized at scope exit,
// and preparing one with a Status naming what failed.
#pragma once

#include <string>

#include "sql_support.h"

namespace motion::sql {

struct Stmt {
  sqlite3_stmt* s = nullptr;
  Stmt() = default;
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  ~Stmt() { sqlite3_finalize(s); }
};

// Prepares `sql` into *out; kIo "<what>: <SQLite's message>" on failure.
inline Status prepare_stmt(sqlite3* db, const std::string& sql, Stmt* out, const std::string& what) {
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &out->s, nullptr) != SQLITE_OK) {
    return Status(ErrorCode::kIo, what + ": " + sqlite3_errmsg(db));
  }
  return Status();
}

// Runs SQL without results; kIo with SQLite's message on failure.
inline Status exec_sql(sqlite3* db, const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    Status s(ErrorCode::kIo, err ? err : sqlite3_errmsg(db));
    sqlite3_free(err);
    return s;
  }
  return Status();
}

}  // namespace motion::sql
