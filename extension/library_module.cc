#include "sql_support.h"

namespace motion::sql {

int register_library_module(sqlite3* /*db*/) { return SQLITE_OK; }

}  // namespace motion::sql
