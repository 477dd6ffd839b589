// Shared pieces of the `motion` command line: arguments, errors, loading.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "motion/bvh.h"
#include "motion/bvh_precision.h"
#include "motion/codec.h"
#include "motion/encode_option_table.h"
#include "motion/status.h"

namespace motion::cli {

// Exit codes: 0 success, 1 an input or output failed, 2 wrong usage.
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;  // "--from" -> "10"; flags map to ""
  bool has(const std::string& name) const { return options.count(name) != 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const {
    auto it = options.find(name);
    return it == options.end() ? fallback : it->second;
  }
};

// A command's usage line, e.g. "motion info FILE [--position-rule replace|add]".
// Every command also takes -q/--quiet, -v/--verbose and -h/--help.
struct Command {
  const char* name;
  std::string usage;
  std::set<std::string> value_options;  // options that take a value
  std::set<std::string> flag_options;   // options that take none
  std::size_t min_positional;
  std::size_t max_positional;
  int (*run)(const Args&);
  bool encode_options = false;  // takes the encode options (--help lists them)
  const char* summary = "";     // one line for `motion --help`
  const char* example = "";     // one example command line
  int output_arg = -1;          // the positional argument written (-f overwrites it); -1: none
  bool binary_output = false;   // the output is binary (refused on a terminal)
};

// The short forms of the flags every command knows.
inline constexpr const char* kShortFlags[][2] = {
    {"-f", "--force"}, {"-q", "--quiet"}, {"-v", "--verbose"}, {"-h", "--help"}, {"-k", "--k"}};

// Parses argv[first..] for `cmd`; on a usage error prints it and returns false.
// A lone "-" is a positional argument (stdin or stdout).
bool parse_args(const Command& cmd, int argc, char** argv, int first, Args* out);

// Checks the values of the options `args` gives (numbers, names, the encode
// options together): kInvalidArgument naming the option when one is wrong.
// Commands parse the same options again with the same functions.
Status check_option_values(const Command& cmd, const Args& args);

// How much a command says on stderr besides errors: -q nothing (no progress),
// -v what it read, chose and wrote.
enum class Verbosity { kQuiet, kNormal, kVerbose };
void set_verbosity(Verbosity v);
Verbosity verbosity();
// Prints "motion: <line>" to stderr under -v.
void note(const std::string& line);

// Prints "motion: <message>" to stderr and returns kExitFailure.
int fail(const Status& status);
// Prints "motion: <what>" and the usage line to stderr and returns kExitUsage.
int usage_error(const Command& cmd, const std::string& what);
// Prints "motion: <what>" and a pointer to `motion <command> --help`; returns kExitUsage.
int usage_fail(const std::string& command, const std::string& what);

// Reads a BVH file ("-": stdin) honouring --position-rule.
StatusOr<Clip> load_bvh(const Args& args, const std::string& path);
// Parses BVH text already read from `path`, honouring --position-rule.
StatusOr<Clip> parse_bvh_text(const Args& args, const std::string& path, const std::string& text);

// Parses a non-negative integer option (e.g. --from); false with a message when malformed.
bool parse_frame_option(const Args& args, const std::string& name, int fallback, int* out, std::string* error);
// The same for another count: "--layer takes a layer number (0 or more), not 'x'" (`what`: "a layer number").
bool parse_count_option(const Args& args, const std::string& name, const std::string& what, int fallback, int* out,
                        std::string* error);

// Parses a finite number option (e.g. --step); false with a message when malformed.
bool parse_number_option(const Args& args, const std::string& name, double* out, std::string* error);

// A range option (motion search --x): LO..HI, LO.., ..HI or one value V (LO = HI = V).
struct Range {
  std::optional<double> lo;
  std::optional<double> hi;
};
bool parse_range_option(const Args& args, const std::string& name, Range* out, std::string* error);
// The comma-separated numbers of option `name` (or of `fallback` when it is
// absent), each as parse_number_option takes them.
bool parse_number_list(const Args& args, const std::string& name, const std::string& fallback, std::vector<double>* out,
                       std::string* error);

// The encode options (motion/encode_option_table.h) as flags: each one `args`
// gives is set into `o`, then they are checked together; kInvalidArgument
// naming the flag ("--levels must be an integer 0..8, not 9").
Status parse_encode_options(const Args& args, EncodeOptions* o);
// `error` with its options named as flags, as a kInvalidArgument Status.
Status flag_error(const OptionError& error);
// `more` and the encode options' flags that take a value / that take none.
std::set<std::string> with_encode_value_flags(std::set<std::string> more);
std::set<std::string> with_encode_switch_flags(std::set<std::string> more);
// The encode options in a usage line: "[--codec ikbp|...] [--lossless | --max-error E | --step S] ...".
std::string encode_options_usage();
// One line per encode option: flag, what it does, its values and default.
std::string encode_options_help();

// --precision N (decimals 0..kMaxPrintDecimals) in `out`; absent: kExactDecimals.
bool parse_precision_option(const Args& args, int* out, std::string* error);
// The BVH precision for `clip` decoded from `info`: --precision when given,
// else the stream's own (motion/bvh_precision.h).
BvhPrecision output_precision(const Args& args, const StreamInfo& info, const Clip& clip);

// "exact values" or "3 decimals for positions, 4 for rotations", for -v.
std::string precision_text(const BvhPrecision& p);

// --from/--to as an inclusive frame range, defaulting to the whole clip.
Status parse_range(const Args& args, int frames, int* from, int* to);

// A motion stream read from a file, with its parsed header.
struct LoadedStream {
  std::string bytes;
  StreamInfo info;
  const std::uint8_t* data() const { return reinterpret_cast<const std::uint8_t*>(bytes.data()); }
  std::size_t size() const { return bytes.size(); }
};
// Reads `path` ("-": stdin) and its header; errors are prefixed with the path.
StatusOr<LoadedStream> load_stream(const std::string& path);
// `status` with its message prefixed by "path: ".
Status at_path(const std::string& path, const Status& status);

// Writes text to stdout in one call (fails with kIo on a short write).
Status write_stdout(const std::string& text);

// In a command: returns fail(status) when `expr` is not ok.
#define MOTION_RETURN_IF_ERROR_CLI(expr)                                          \
  do {                                                                            \
    ::motion::Status motion_cli_status_ = (expr);                                 \
    if (!motion_cli_status_.ok()) return ::motion::cli::fail(motion_cli_status_); \
  } while (0)

// The commands.
int run_info(const Args& args);
int run_convert(const Args& args);
int run_positions(const Args& args);
int run_compare(const Args& args);
int run_demo(const Args& args);
int run_encode(const Args& args);
int run_decode(const Args& args);
int run_trajectory(const Args& args);
int run_bench(const Args& args);
// motion node (cmd_node.cc): one dqlite node of a replicated library (docs/cluster.md).
int run_node(const Args& args);

// Bytes a shell command writes to stdout and the seconds it took (-1 on failure).
std::pair<std::size_t, double> run_command(const std::string& cmd);
// "a,b,,c" -> {"a", "b", "c"}: a comma-separated option's non-empty items.
std::vector<std::string> split_list(const std::string& text);

// `s` in single quotes for /bin/sh.
std::string shell_quote(const std::string& s);

}  // namespace motion::cli
