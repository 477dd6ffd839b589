// `motion CMD --help`: the usage line, every option with its default, and an
// example. scripts/man-page.py builds docs/man/motion.1 from these texts.
#pragma once

#include <ostream>

#include "cli.h"

namespace motion::cli {

// The help of one command.
void print_command_help(const Command& cmd, std::ostream& os);

}  // namespace motion::cli
