#include "sql_support.h"

namespace motion::sql {

int register_table_functions(sqlite3* /*db*/) { return SQLITE_OK; }

}  // namespace motion::sql
