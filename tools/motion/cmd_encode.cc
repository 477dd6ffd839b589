// motion encode IN.bvh OUT.mot [--codec C] [--lossless | --max-error E | --step S] [--segment N] [--lambda L] [--shell D]
#include <cmath>
#include <cstdio>

#include "cli.h"
#include "motion/codec.h"
#include "motion/json_writer.h"

namespace motion::cli {

int run_encode(const Args& args) {
  EncodeOptions opt;
  std::string error;
  if (args.has("--codec") && !parse_codec_name(args.get("--codec"), &opt.codec)) {
    return fail(Status(ErrorCode::kInvalidArgument, "unknown codec '" + args.get("--codec") + "'"));
  }
  const int modes = (args.has("--lossless") ? 1 : 0) + (args.has("--max-error") ? 1 : 0) + (args.has("--step") ? 1 : 0);
  if (modes > 1) return fail(Status(ErrorCode::kInvalidArgument, "give at most one of --lossless, --max-error, --step"));
  if (args.has("--lossless")) {
    opt.mode = CodingMode::kLossless;
  } else if (args.has("--step")) {
    opt.mode = CodingMode::kStep;
    if (!parse_number_option(args, "--step", &opt.step, &error)) return fail(Status(ErrorCode::kInvalidArgument, error));
  } else {
    opt.mode = CodingMode::kMaxError;
    if (args.has("--max-error") && !parse_number_option(args, "--max-error", &opt.max_error, &error)) {
      return fail(Status(ErrorCode::kInvalidArgument, error));
    }
  }
  if (args.has("--shell") && !parse_number_option(args, "--shell", &opt.shell, &error)) {
    return fail(Status(ErrorCode::kInvalidArgument, error));
  }
  if (args.has("--lambda") && !parse_number_option(args, "--lambda", &opt.lambda, &error)) {
    return fail(Status(ErrorCode::kInvalidArgument, error));
  }
  if (!parse_frame_option(args, "--segment", 0, &opt.segment, &error)) return fail(Status(ErrorCode::kInvalidArgument, error));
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
