// Internal to the extension: what every SQL entry point shares. Include this
// (not sqlite3ext.h directly) in every extension file but motion_extension.cc.
#pragma once

#include <sqlite3ext.h>

#include <cstdint>
#include <string>

#include "motion/status.h"

SQLITE_EXTENSION_INIT3

namespace motion::sql {

// Sets the function's error from `status`: message "motion: <message>", and
// SQLITE_TOOBIG / SQLITE_NOMEM / SQLITE_ERROR as the code says.
void result_status(sqlite3_context* ctx, const Status& status);

// Each returns SQLITE_OK or an SQLite error code; called once from sqlite3_motion_init.
int register_scalar_functions(sqlite3* db);
int register_table_functions(sqlite3* db);
int register_library_module(sqlite3* db);

}  // namespace motion::sql
