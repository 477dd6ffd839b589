// motion encode IN.bvh OUT.mot [the encode options, motion/encode_option_table.h]
#include <optional>

#include "cli.h"
#include "motion/codec.h"
#include "motion/json_writer.h"

namespace motion::cli {

int run_encode(const Args& args) {
  EncodeOptions opt;
  MOTION_RETURN_IF_ERROR_CLI(parse_encode_options(args, &opt));
  StatusOr<Clip> clip = load_bvh(args, args.positional[0]);
  if (!clip.ok()) return fail(clip.status());
  if (std::optional<OptionError> e = check_encode_options(opt, &*clip)) {
    return fail(at_path(args.positional[0], flag_error(*e)));
  }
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
