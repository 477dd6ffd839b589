#include "sql_work_scope.h"

#include <algorithm>

#include "sql_support.h"

namespace motion::sql {
namespace {

constexpr std::uint64_t kFloorValues = std::uint64_t{1} << 20;

}  // namespace

SqlWorkScope::SqlWorkScope(sqlite3* db) : db_(db), limits_(), scope_(limits_) {
  // A tiny length limit still lets a call decode a segment or two (8 MiB of values).
  limits_.max_decoded_values = std::max<std::uint64_t>(length_limit(db) / sizeof(double), kFloorValues);
  limits_.limit_source = "max(SQLITE_LIMIT_LENGTH / 8, 2^20)";
  limits_.interrupted = &SqlWorkScope::interrupted;
  limits_.context = this;
}

SqlWorkScope::~SqlWorkScope() { sqlite3_finalize(probe_); }

bool SqlWorkScope::interrupted(void* self) {
  auto* s = static_cast<SqlWorkScope*>(self);
  if (!s->probe_ && sqlite3_prepare_v2(s->db_, "SELECT 1", -1, &s->probe_, nullptr) != SQLITE_OK) {
    // Preparing fails with SQLITE_INTERRUPT too (or runs out of memory): either way, stop.
    return true;
  }
  const int rc = sqlite3_step(s->probe_);
  sqlite3_reset(s->probe_);
  return rc == SQLITE_INTERRUPT;
}

}  // namespace motion::sql
