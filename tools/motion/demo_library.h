// The library half of `motion demo`: imports the demo clips into DIR/library.db
// (a motion_library table, FKBC) and runs the example queries on it, printing
// sizes against BVH and xz, the errors and the preview timings.
#pragma once

#include <string>
#include <vector>

#include "cli.h"

namespace motion::cli {

// 0 on success, else the exit status (the failure already reported).
int demo_library(const std::string& dir, const std::vector<std::string>& bvh_files);

}  // namespace motion::cli
