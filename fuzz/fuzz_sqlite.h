// The SQL targets' connection: an in-memory database with the extension
// registered in-process. The extension's sources are compiled into the
// fuzzers with SQLITE_CORE (fuzz/CMakeLists.txt, motion_extension_core):
// SQLITE_EXTENSION_INIT1/2/3 are then empty and every sqlite3_* call goes
// straight to libsqlite3, so the fuzzer needs no dlopen and the sanitizers and
// coverage see one program.
#pragma once

#include <sqlite3ext.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_support.h"

extern "C" int sqlite3_motion_init(sqlite3* db, char** err, const sqlite3_api_routines* api);

namespace motion_fuzz {

// A new in-memory connection with the motion functions and modules registered.
inline sqlite3* open_motion_db() {
  sqlite3* db = nullptr;
  MOTION_FUZZ_CHECK(sqlite3_open(":memory:", &db) == SQLITE_OK, "sqlite3_open");
  MOTION_FUZZ_CHECK(sqlite3_motion_init(db, nullptr, nullptr) == SQLITE_OK, "sqlite3_motion_init");
  return db;
}

// The result codes a statement may end with on bad input: anything else
// (SQLITE_MISUSE, SQLITE_INTERNAL, SQLITE_NOMEM without a memory limit ...) is a bug.
inline bool acceptable_rc(int rc) {
  switch (rc & 0xFF) {
    case SQLITE_OK:
    case SQLITE_DONE:
    case SQLITE_ROW:
    case SQLITE_ERROR:
    case SQLITE_TOOBIG:
    case SQLITE_CONSTRAINT:
    case SQLITE_CORRUPT:
    case SQLITE_RANGE:
    case SQLITE_MISMATCH: return true;
    default: return false;
  }
}

// Steps `s` to the end, reading every column of every row (so that lazily
// computed columns are computed). Returns the final result code.
inline int drain(sqlite3* db, sqlite3_stmt* s) {
  int rc;
  int rows = 0;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW && rows++ < 100000) {
    for (int i = 0; i < sqlite3_column_count(s); ++i) {
      if (sqlite3_column_type(s, i) == SQLITE_BLOB) (void)sqlite3_column_blob(s, i);
      else (void)sqlite3_column_text(s, i);
      (void)sqlite3_column_bytes(s, i);
    }
  }
  if (!acceptable_rc(rc)) {
    std::fprintf(stderr, "statement ended with %d: %s\n  %s\n", rc, sqlite3_errmsg(db), sqlite3_sql(s));
    std::abort();
  }
  return rc;
}

}  // namespace motion_fuzz
