#include "sql_support.h"

namespace motion::sql {

int register_scalar_functions(sqlite3* /*db*/) { return SQLITE_OK; }

}  // namespace motion::sql
