// The `library` argument of the functions over a motion_library table
// (motion_search, motion_nearest): a table's name as TEXT, found in main.
#pragma once

#include <string>

#include "sql_support.h"

namespace motion::sql {

// The name (as SQLite spells it) of the motion_library table in main that
// `library` names, case-insensitively; kInvalidArgument "<fn>: library: ..."
// for a value that is not TEXT or names no such table.
StatusOr<std::string> library_table_arg(sqlite3* db, sqlite3_value* library, const char* fn);

}  // namespace motion::sql
