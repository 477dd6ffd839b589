// The output of `motion search` and `motion nearest`: the rows of one
// statement as an aligned text table (a header of the column names, numbers
// right-aligned) or, with --json, a JSON array of objects (numbers as
// numbers, in the shortest form that reads back the same).
#pragma once

#include <sqlite3.h>

#include <string>

#include "cli.h"

namespace motion::cli {

// Steps `s` to its end and writes its rows to stdout; `what` names the query in errors.
Status print_rows(sqlite3* db, sqlite3_stmt* s, bool json, const std::string& what);

}  // namespace motion::cli
