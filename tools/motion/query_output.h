// The output of `motion search` and `motion nearest`: the rows of one
// statement as an aligned text table (a header of the column names, numbers
// right-aligned) or, with --json, a JSON array of objects (numbers as
// numbers, in the shortest form that reads back the same).
#pragma once

#include <string>

#include "library_sql.h"

namespace motion::cli {

// Writes the rows of a query (from a database file or a cluster) to stdout.
Status print_rows(const SqlRows& rows, bool json);

}  // namespace motion::cli
