// `motion bench query PATH...`: motion_search against the brute-force query (bench_query.cc).
#pragma once

#include <string>
#include <vector>

#include "cli.h"

namespace motion::cli {

int bench_query(const Args& args, const std::vector<std::string>& files);

}  // namespace motion::cli
