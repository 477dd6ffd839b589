// motion: the command line of sqlite-motion. docs/cli.md describes every command.
#include <csignal>
#include <cstring>
#include <iostream>

#include "cli.h"
#include "cli_interrupt.h"
#include "library_db.h"
#include "motion/version.h"
#include "viewer_commands.h"

namespace {

using motion::cli::Command;

const Command kCommands[] = {
    {"info", "motion info FILE [--position-rule replace|add]", {"--position-rule"}, {}, 1, 1, motion::cli::run_info},
    {"convert",
     "motion convert IN.bvh OUT.bvh [--position-rule replace|add]",
     {"--position-rule"},
     {},
     2,
     2,
     motion::cli::run_convert},
    {"positions",
     "motion positions IN.bvh [--from A] [--to B] [--position-rule replace|add]",
     {"--from", "--to", "--position-rule"},
     {},
     1,
     1,
     motion::cli::run_positions},
    {"compare",
     "motion compare A.bvh B.bvh [--shell D] [--position-rule replace|add]",
     {"--position-rule", "--shell"},
     {},
     2,
     2,
     motion::cli::run_compare},
    {"encode", "motion encode IN.bvh OUT.mot " + motion::cli::encode_options_usage() + " [--position-rule replace|add]",
     motion::cli::with_encode_value_flags({"--position-rule"}), motion::cli::with_encode_switch_flags({}), 2, 2,
     motion::cli::run_encode, true},
    {"decode",
     "motion decode IN.mot OUT.bvh [--from A] [--to B] [--level L]",
     {"--from", "--to", "--level"},
     {},
     2,
     2,
     motion::cli::run_decode},
    {"trajectory",
     "motion trajectory IN.mot JOINT [--from A] [--to B]",
     {"--from", "--to"},
     {},
     2,
     2,
     motion::cli::run_trajectory},
    {"import", "motion import DB PATH... " + motion::cli::encode_options_usage() + " [--jobs N] [--table T]",
     motion::cli::with_encode_value_flags({"--jobs", "--table"}), motion::cli::with_encode_switch_flags({}), 2, 100000,
     motion::cli::run_import, true},
    {"ls", "motion ls DB [--table T]", {"--table"}, {}, 1, 1, motion::cli::run_ls},
    {"export",
     "motion export DB NAME OUT.bvh [--from A] [--to B] [--level L] [--table T]",
     {"--from", "--to", "--level", "--table"},
     {},
     3,
     3,
     motion::cli::run_export},
    {"bench",
     "motion bench rd|archive|library PATH... [--codec ikbp,fkbc,spblf,ibkf,dwt] [--steps S,...] "
     "[--max-errors E,...] [--step S (archive)] [--position-rule replace|add] | motion bench plot CSV OUT.png",
     {"--codec", "--steps", "--max-errors", "--step", "--position-rule"},
     {},
     2,
     100000,
     motion::cli::run_bench},
    {"demo", "motion demo [DIR]", {}, {}, 0, 1, motion::cli::run_demo},
    {"thumbnail",
     "motion thumbnail IN OUT.png [--poses N] [--view front|side|top] [--width W] [--height H] [--level L] "
     "[--joints] [--position-rule replace|add]",
     {"--poses", "--view", "--width", "--height", "--level", "--position-rule"},
     {"--joints"},
     2,
     2,
     motion::cli::run_thumbnail},
    {"serve",
     "motion serve DB [--host H] [--port P] [--table T]",
     {"--host", "--port", "--table"},
     {},
     1,
     1,
     motion::cli::run_serve},
};

int print_usage(std::ostream& os) {
  os << "usage: motion COMMAND [ARGS]\n\ncommands:\n";
  for (const Command& c : kCommands) os << "  " << c.usage << "\n";
  os << "  motion --version\n  motion COMMAND --help\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);  // a closed pipe is a write error, not a signal
  motion::cli::install_interrupt_handler();
  const motion::cli::InterruptScope interruptible;
  if (argc < 2) {
    print_usage(std::cerr);
    return motion::cli::kExitUsage;
  }
  std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") return print_usage(std::cout);
  if (name == "--version") {
    std::cout << "motion " << motion::version_string() << "\n";
    return 0;
  }
  for (const Command& c : kCommands) {
    if (name != c.name) continue;
    if (argc == 3 && (std::strcmp(argv[2], "--help") == 0 || std::strcmp(argv[2], "-h") == 0)) {
      std::cout << "usage: " << c.usage << "\n";
      if (c.encode_options)
        std::cout << "\nencode options (docs/cli.md; in SQL the JSON keys of docs/sql.md):\n"
                  << motion::cli::encode_options_help();
      return 0;
    }
    motion::cli::Args args;
    if (!motion::cli::parse_args(c, argc, argv, 2, &args)) return motion::cli::kExitUsage;
    try {
      const int rc = c.run(args);
      return motion::cli::interrupted() ? motion::cli::kExitInterrupted : rc;
    } catch (const std::bad_alloc&) {
      std::cerr << "motion: out of memory\n";
      return motion::cli::kExitFailure;
    } catch (const std::exception& e) {
      std::cerr << "motion: internal error: " << e.what() << "\n";
      return motion::cli::kExitFailure;
    }
  }
  std::cerr << "motion: unknown command '" << name << "'\n";
  print_usage(std::cerr);
  return motion::cli::kExitUsage;
}
