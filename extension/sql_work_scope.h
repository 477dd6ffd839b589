// The codec's work limits for one SQL call (docs/reliability.md, "Resource
// bounds"): while a SqlWorkScope lives, a decode on this thread holds at most
// max(SQLITE_LIMIT_LENGTH / 8, 2^20) decoded values at once (the largest value
// the connection handles, as doubles, but at least 8 MiB), and sqlite3_interrupt(db) stops
// decoding, encoding and BVH parsing within a few thousand values, with
// kInterrupted (SQLITE_INTERRUPT).
#pragma once

#include <sqlite3ext.h>

#include "motion/work_limits.h"

namespace motion::sql {

class SqlWorkScope {
 public:
  explicit SqlWorkScope(sqlite3* db);
  ~SqlWorkScope();
  SqlWorkScope(const SqlWorkScope&) = delete;
  SqlWorkScope& operator=(const SqlWorkScope&) = delete;

 private:
  // SQLite 3.40 has no sqlite3_is_interrupted: a statement stepped while the
  // connection is interrupted fails with SQLITE_INTERRUPT, so a trivial one
  // is the probe.
  static bool interrupted(void* self);

  sqlite3* db_;
  sqlite3_stmt* probe_ = nullptr;
  WorkLimits limits_;
  WorkScope scope_;
};

}  // namespace motion::sql
