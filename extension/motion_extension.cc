// sqlite-motion: the loadable SQLite extension (docs/sql.md).
//
//   sqlite> .load build/lib/motion
//   sqlite> SELECT motion_version();
//   0.1.0
//
// The extension files only translate SQL values to codec calls and back; no
// codec logic lives in them. No C++ exception crosses into SQLite.
#include <sqlite3ext.h>

#include "motion/version.h"

SQLITE_EXTENSION_INIT1

namespace motion::sql {
int register_scalar_functions(sqlite3* db);
int register_table_functions(sqlite3* db);
int register_library_module(sqlite3* db);
int register_search_function(sqlite3* db);
int register_nearest_function(sqlite3* db);
}  // namespace motion::sql

namespace {

void motion_version_func(sqlite3_context* ctx, int /*argc*/, sqlite3_value** /*argv*/) {
  sqlite3_result_text(ctx, motion::version_string(), -1, SQLITE_STATIC);
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int sqlite3_motion_init(sqlite3* db, char** /*pzErrMsg*/,
                                                                          const sqlite3_api_routines* pApi) {
  SQLITE_EXTENSION_INIT2(pApi);
  int rc = sqlite3_create_function_v2(db, "motion_version", 0, SQLITE_UTF8 | SQLITE_DETERMINISTIC | SQLITE_INNOCUOUS,
                                      nullptr, motion_version_func, nullptr, nullptr, nullptr);
  if (rc == SQLITE_OK) rc = motion::sql::register_scalar_functions(db);
  if (rc == SQLITE_OK) rc = motion::sql::register_table_functions(db);
  if (rc == SQLITE_OK) rc = motion::sql::register_library_module(db);
  if (rc == SQLITE_OK) rc = motion::sql::register_search_function(db);
  if (rc == SQLITE_OK) rc = motion::sql::register_nearest_function(db);
  return rc;
}
