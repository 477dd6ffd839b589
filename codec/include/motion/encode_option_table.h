// The one definition of the encode options: the names, kinds, ranges,
// defaults and help text of what motion::EncodeOptions can be set to by name.
// The command line (`motion encode --levels 3`), the SQL options JSON
// (`motion_encode(bvh, '{"levels":3}')`) and the library table's
// `options='{...}'` all read their values through it:
//
//   motion::EncodeOptionSetter s;
//   const motion::EncodeOption& levels = *motion::find_encode_option("levels");
//   if (auto e = s.set_text(levels, "3")) fail(e->render(motion::OptionSyntax::kCommandLine));
//   if (auto e = s.finish()) ...;                 // the checks across options
//   motion::EncodeOptions o = s.options();
//
// Each caller reads a value in its own syntax (the text after a flag, a JSON
// value) and hands it here as an OptionValue. Errors come back as OptionError,
// whose message names options by placeholders ("{levels} must be an integer
// 0..8"): render() spells each name in the caller's vocabulary, `"levels"` for
// JSON and SQL, `--levels` for the command line. encode_clip() checks its
// options with check_encode_options() and renders them as JSON names; a caller
// that wants its own names calls check_encode_options() first.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "motion/codec.h"
#include "motion/export.h"
#include "motion/skeleton.h"

MOTION_API_BEGIN
namespace motion {

// What an option's value is.
enum class OptionKind {
  kCodec,        // a codec name (codec_name)
  kSwitch,       // true or false; on the command line a flag without a value, which sets `flag_sets`
  kNumber,       // a finite number >= min (> min when `above_min`), <= max
  kInteger,      // a whole number in min..max
  kNames,        // a list of joint names; on the command line comma separated (a,b)
  kFrameRanges,  // a list of inclusive 0-based frame ranges; on the command line 10-40,100-120 (7 is 7-7)
  kIntegers,     // a list of whole numbers in min..max; on the command line comma separated (8,2,1)
};

struct EncodeOption {
  const char* name;  // the JSON key and the EncodeOptions field: "max_error"
  const char* flag;  // the command-line flag: "--max-error" ("--no-fk-compensation" for fk_compensation)
  OptionKind kind;
  double min;  // kNumber, kInteger: the range
  double max;
  bool above_min;             // kNumber: min itself is refused
  bool flag_sets;             // kSwitch: the value the command-line flag sets
  bool coding_mode;           // lossless, max_error, step: at most one of them
  const char* metavar;        // the value in usage lines: "E" ("" for switches)
  const char* default_value;  // in words: "0.001 x the skeleton height"
  const char* help;           // one sentence
};

// Every option, in the order of usage lines and documentation.
std::span<const EncodeOption> encode_option_table();
// By name ("max_error"); nullptr when there is none.
const EncodeOption* find_encode_option(std::string_view name);

// Whose vocabulary an option's name and values are spelled in.
enum class OptionSyntax {
  kJson,         // "levels"; values as JSON: "ikbp", true, [[0, 9]]
  kCommandLine,  // --levels; values as flag text: ikbp, 0-9
};
// `"levels"` or `--levels`.
std::string option_display_name(const EncodeOption& option, OptionSyntax syntax);
// What a value must be, as errors and help say it: "an integer 0..8", "a number > 0".
std::string option_values_text(const EncodeOption& option, OptionSyntax syntax);

// A refused value or combination of options. `message` names options as
// "{name}" and frame ranges as "{range:A:B}" (a literal brace is doubled);
// render() spells them in the caller's syntax ("levels" / --levels, [A, B] / A-B).
struct OptionError {
  std::string message;
  std::string render(OptionSyntax syntax) const;
};

// A value as a caller read it: bool (kSwitch), double (kNumber, kInteger),
// string (kCodec), names (kNames), [from, to] pairs (kFrameRanges), numbers
// (kIntegers); monostate
// for a value of no shape an option takes, which set() refuses with the
// option's "must be ..." error.
using OptionValue = std::variant<std::monostate, bool, double, std::string, std::vector<std::string>,
                                 std::vector<std::pair<double, double>>, std::vector<double>>;

// Sets options by name, each value checked against its option's kind and
// range, and then checks them together (finish). Setting an option twice keeps
// the last value.
class EncodeOptionSetter {
 public:
  explicit EncodeOptionSetter(const EncodeOptions& start = EncodeOptions()) : options_(start) {}

  std::optional<OptionError> set(const EncodeOption& option, const OptionValue& value);
  // The command line's text form of a value (a switch's flag: set(option, option.flag_sets)).
  std::optional<OptionError> set_text(const EncodeOption& option, std::string_view text);
  // At most one coding-mode option, then check_encode_options without a clip.
  std::optional<OptionError> finish() const;

  const EncodeOptions& options() const { return options_; }

 private:
  EncodeOptions options_;
  std::vector<const EncodeOption*> modes_;  // the coding-mode options given
};

// Checks options however they were set: each field in its range or at its
// "default" value (codec.h), and the options that apply only to some codecs.
// With a clip, also what depends on it: ROI joints that exist, ROI frames
// within its frames.
std::optional<OptionError> check_encode_options(const EncodeOptions& options, const Clip* clip = nullptr);

// The value of `option` in `options`, as set() takes it; nullopt when the
// option is at its default (the codec always has a value).
std::optional<OptionValue> encode_option_value(const EncodeOption& option, const EncodeOptions& options);

}  // namespace motion
MOTION_API_END
