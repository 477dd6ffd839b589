// motion encode IN.bvh OUT.mot [--codec C] [--lossless | --max-error E | --step S] [--segment N] [--lambda L] [--shell D]
//   [--levels K] [--roi-joints a,b] [--roi-frames 10-40,100-120] [--no-fk-compensation]
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cli.h"
#include "motion/codec.h"
#include "motion/json_writer.h"

namespace motion::cli {
namespace {

// "10-40,100-120" -> {(10, 40), (100, 120)}; a single frame "7" is 7-7.
bool parse_frame_ranges(const std::string& text, std::vector<std::pair<int, int>>* out, std::string* error) {
  for (const std::string& item : split_list(text)) {
    const std::size_t dash = item.find('-');
    const std::string a = item.substr(0, dash);
    const std::string b = dash == std::string::npos ? a : item.substr(dash + 1);
    char* end_a = nullptr;
    char* end_b = nullptr;
    const long fa = std::strtol(a.c_str(), &end_a, 10);
    const long fb = std::strtol(b.c_str(), &end_b, 10);
    if (a.empty() || b.empty() || *end_a != 0 || *end_b != 0 || fa < 0 || fb < fa || fb > 0x7FFFFFFF) {
      *error = "--roi-frames: '" + item + "' is not a frame range A-B with 0 <= A <= B";
      return false;
    }
    out->emplace_back(static_cast<int>(fa), static_cast<int>(fb));
  }
  return true;
}

}  // namespace

int run_encode(const Args& args) {
  EncodeOptions opt;
  std::string error;
  MOTION_RETURN_IF_ERROR_CLI(parse_coding_options(args, &opt));
  if (args.has("--shell") && !parse_number_option(args, "--shell", &opt.shell, &error)) {
    return fail(Status(ErrorCode::kInvalidArgument, error));
  }
  if (args.has("--lambda") && !parse_number_option(args, "--lambda", &opt.lambda, &error)) {
    return fail(Status(ErrorCode::kInvalidArgument, error));
  }
  if (!parse_frame_option(args, "--levels", -1, &opt.levels, &error)) return fail(Status(ErrorCode::kInvalidArgument, error));
  opt.roi_joints = split_list(args.get("--roi-joints"));
  if (!parse_frame_ranges(args.get("--roi-frames"), &opt.roi_frames, &error)) {
    return fail(Status(ErrorCode::kInvalidArgument, error));
  }
  opt.fk_compensation = !args.has("--no-fk-compensation");
  StatusOr<Clip> clip = load_bvh(args, args.positional[0]);
  if (!clip.ok()) return fail(clip.status());
  EncodeReport report;
  StatusOr<std::vector<std::uint8_t>> stream = encode_clip(*clip, opt, &report);
  if (!stream.ok()) return fail(Status(stream.status().code(), args.positional[0] + ": " + stream.status().message()));
  MOTION_RETURN_IF_ERROR_CLI(write_binary_file(args.positional[1], *stream));
  JsonWriter j;
  j.begin_object();
  j.key("codec").value(codec_name(opt.codec));
  j.key("bytes").value(static_cast<std::int64_t>(report.bytes));
  j.key("bits_per_value").value(report.bits_per_value);
  j.key("entropy_bits_per_value").value(report.entropy_bits_per_value);
  j.key("max_position_error").value(report.max_position_error);
  j.key("mean_position_error").value(report.mean_position_error);
  j.key("max_shell_error").value(report.max_shell_error);
  j.key("mode").value(mode_name(opt.mode));
  j.key("step").value(report.step);
  j.end_object();
  Status s = write_stdout(j.str() + "\n");
  return s.ok() ? 0 : fail(s);
}

}  // namespace motion::cli
