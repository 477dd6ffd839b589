// motion: the command line of sqlite-motion. docs/cli.md describes every command.
#include <csignal>
#include <cstring>
#include <iostream>

#include "cli.h"
#include "cli_help.h"
#include "cli_interrupt.h"
#include "cli_io.h"
#include "library_db.h"
#include "motion/version.h"
#include "viewer_commands.h"

namespace {

using motion::cli::Command;

const Command kCommands[] = {
    {"info",
     "motion info FILE [--position-rule replace|add]",
     {"--position-rule"},
     {},
     1,
     1,
     motion::cli::run_info,
     false,
     "One JSON object describing a BVH file or a stream (FILE '-': stdin).",
     "motion info walk.mot"},
    {"convert",
     "motion convert IN.bvh OUT.bvh [--position-rule replace|add] [-f]",
     {"--position-rule"},
     {"--force"},
     2,
     2,
     motion::cli::run_convert,
     false,
     "Read a BVH file and write it back, values exact ('-': stdin / stdout).",
     "motion convert in.bvh out.bvh",
     1},
    {"positions",
     "motion positions IN.bvh [--from A] [--to B] [--position-rule replace|add]",
     {"--from", "--to", "--position-rule"},
     {},
     1,
     1,
     motion::cli::run_positions,
     false,
     "World positions of every joint and End Site as CSV (IN '-': stdin).",
     "motion positions walk.bvh --from 0 --to 9"},
    {"compare",
     "motion compare A.bvh B.bvh [--shell D] [--position-rule replace|add]",
     {"--position-rule", "--shell"},
     {},
     2,
     2,
     motion::cli::run_compare,
     false,
     "Position and angle errors of B against A as JSON (one of them '-': stdin).",
     "motion compare walk.bvh decoded.bvh --shell 2"},
    {"encode",
     "motion encode IN.bvh OUT.mot " + motion::cli::encode_options_usage() + " [--position-rule replace|add] [-f]",
     motion::cli::with_encode_value_flags({"--position-rule"}), motion::cli::with_encode_switch_flags({"--force"}), 2,
     2, motion::cli::run_encode, true,
     "Encode a BVH file into a motion stream; a JSON report on stdout (on stderr when OUT is '-').",
     "motion encode walk.bvh walk.mot --codec ikbp --max-error 0.1", 1, true},
    {"decode",
     "motion decode IN.mot OUT.bvh [--from A] [--to B] [--level L] [--layer Q] [--precision N] [-f]",
     {"--from", "--to", "--level", "--layer", "--precision"},
     {"--force"},
     2,
     2,
     motion::cli::run_decode,
     false,
     "Decode a stream (or frames of it) to BVH text ('-': stdin / stdout).",
     "motion decode walk.mot - --from 100 --to 199 | less",
     1},
    {"trajectory",
     "motion trajectory IN.mot JOINT [--from A] [--to B]",
     {"--from", "--to"},
     {},
     2,
     2,
     motion::cli::run_trajectory,
     false,
     "One joint's world positions from a stream as CSV (IN '-': stdin).",
     "motion trajectory walk.mot LeftHand --from 0 --to 99"},
    {"import",
     "motion import DB|--cluster HOST:PORT,... PATH... " + motion::cli::encode_options_usage() +
         " [--jobs N] [--table T]",
     motion::cli::with_encode_value_flags({"--jobs", "--table", "--cluster"}),
     motion::cli::with_encode_switch_flags({}), 2, 100000, motion::cli::run_import, true,
     "Encode BVH files and folders (recursively) into a motion_library table; a JSON summary on stdout.",
     "motion import lib.db corpus/ --codec spblf --lossless --jobs 2"},
    {"ls",
     "motion ls DB|--cluster HOST:PORT,... [--table T]",
     {"--table", "--cluster"},
     {},
     1,
     1,
     motion::cli::run_ls,
     false,
     "One CSV row per clip of a motion_library table.",
     "motion ls lib.db"},
    {"export",
     "motion export DB|--cluster HOST:PORT,... NAME OUT.bvh [--from A] [--to B] [--level L] [--precision N] "
     "[--table T] [-f]",
     {"--from", "--to", "--level", "--table", "--precision", "--cluster"},
     {"--force"},
     3,
     3,
     motion::cli::run_export,
     false,
     "Write a clip of a motion_library table as BVH text (OUT '-': stdout).",
     "motion export lib.db 01_01 - --from 0 --to 119",
     2},
    {"node",
     "motion node --id N --address HOST:PORT --data DIR [--join HOST:PORT,...]",
     {"--id", "--address", "--data", "--join"},
     {},
     0,
     0,
     motion::cli::run_node,
     false,
     "Run one node of a replicated motion library (dqlite); id 1 founds a cluster, others --join it.",
     "motion node --id 2 --address 127.0.0.1:9002 --data node2 --join 127.0.0.1:9001"},

    {"search",
     "motion search DB|--cluster HOST:PORT,... JOINT [--x R] [--y R] [--z R] [--frame R] [--clip NAME] [--table T] "
     "[--json]",
     {"--x", "--y", "--z", "--frame", "--clip", "--table", "--cluster"},
     {"--json"},
     2,
     2,
     motion::cli::run_search,
     false,
     "Frames where a joint is within ranges (LO..HI, LO.., ..HI), from the library's spatial index; a table.",
     "motion search lib.db Hand_R --y 170.. --frame 0..499"},
    {"nearest",
     "motion nearest DB|--cluster HOST:PORT,... CLIP FRAME [-k K] [--exclude clip|N] [--table T] [--json]",
     {"--k", "--exclude", "--table", "--cluster"},
     {"--json"},
     3,
     3,
     motion::cli::run_nearest,
     false,
     "The K frames of the library whose pose is nearest to frame FRAME of CLIP (docs/pose.md); a table.",
     "motion nearest lib.db 01_01 40 -k 5 --exclude clip"},
    {"bench",
     "motion bench rd|archive|library PATH... [--codec ikbp,fkbc,spblf,ibkf,dwt] [--steps S,...] "
     "[--max-errors E,...] [--step S (archive)] [--layers Q (library)] [--position-rule replace|add] | motion bench "
     "plot CSV OUT.png",
     {"--codec", "--steps", "--max-errors", "--step", "--layers", "--position-rule"},
     {},
     2,
     100000,
     motion::cli::run_bench,
     false,
     "Benchmarks: rate-distortion (rd), against xz and zstd (archive), the SQL library; plot draws rd CSV.",
     "motion bench rd corpus/cmu --codec ikbp --max-errors 0.05,0.1"},
    {"demo",
     "motion demo [DIR]",
     {},
     {},
     0,
     1,
     motion::cli::run_demo,
     false,
     "The main job on the built-in clips: write, read back, encode, import, query (DIR default build/demo).",
     "motion demo /tmp/demo"},
    {"thumbnail",
     "motion thumbnail IN OUT.png [--poses N] [--view front|side|top] [--width W] [--height H] [--level L] "
     "[--joints] [--position-rule replace|add] [-f]",
     {"--poses", "--view", "--width", "--height", "--level", "--position-rule"},
     {"--joints", "--force"},
     2,
     2,
     motion::cli::run_thumbnail,
     false,
     "A filmstrip PNG of N evenly spaced poses of a BVH file or a stream (IN '-': stdin, OUT '-': stdout).",
     "motion thumbnail walk.mot walk.png --poses 8 --view side",
     1,
     true},
    {"serve",
     "motion serve DB [--host H] [--port P] [--table T] [--compare DB2]",
     {"--host", "--port", "--table", "--compare"},
     {},
     1,
     1,
     motion::cli::run_serve,
     false,
     "Browse a motion library in the web browser: a read-only local server (docs/viewer.md).",
     "motion serve build/demo/library.db --port 8470"},
};

int print_usage(std::ostream& os) {
  os << "usage: motion COMMAND [ARGS]   (motion COMMAND --help: its options, defaults and an example)\n\ncommands:\n";
  for (const Command& c : kCommands) {
    std::string name = c.name;
    name.resize(12, ' ');
    os << "  " << name << c.summary << "\n";
  }
  os << "\n  motion --version      the version\n  motion COMMAND --help  a command's options\n";
  os << "\nexit status: 0 done, 1 bad data or a failed read or write, 2 wrong usage, 130 interrupted.\n";
  return 0;
}

bool asks_for_help(int argc, char** argv) {
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) return true;
  }
  return false;
}

// Options, verbosity and the output, checked before the command works.
int prepare(const Command& c, const motion::cli::Args& args) {
  using namespace motion::cli;
  const motion::Status values = check_option_values(c, args);
  if (!values.ok()) return usage_error(c, values.message());
  if (args.has("--quiet") && args.has("--verbose")) return usage_error(c, "-q and -v exclude each other");
  set_verbosity(args.has("--quiet")     ? Verbosity::kQuiet
                : args.has("--verbose") ? Verbosity::kVerbose
                                        : Verbosity::kNormal);
  // --cluster stands in for a library command's database file, the first positional argument.
  const int output_arg = c.output_arg - (args.has("--cluster") ? 1 : 0);
  if (output_arg >= 0 && static_cast<std::size_t>(output_arg) < args.positional.size()) {
    const std::string& out = args.positional[static_cast<std::size_t>(output_arg)];
    const motion::Status ok = check_output(out, c.binary_output, args.has("--force"));
    if (!ok.ok()) return fail(ok);
  }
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
    if (asks_for_help(argc, argv)) {
      motion::cli::print_command_help(c, std::cout);
      return 0;
    }
    motion::cli::Args args;
    if (!motion::cli::parse_args(c, argc, argv, 2, &args)) return motion::cli::kExitUsage;
    if (const int rc = prepare(c, args); rc != 0) return rc;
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
