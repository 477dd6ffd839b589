// motion encode IN.bvh OUT.mot [the encode options, motion/encode_option_table.h]
#include <cstdio>
#include <optional>
#include <string_view>

#include "cli.h"
#include "cli_io.h"
#include "cli_progress.h"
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
  const std::string name = input_name(args.positional[0]);
  StatusOr<std::vector<std::uint8_t>> stream = [&] {
    const EncodeProgress progress(name, show_progress());
    return encode_clip(*clip, opt, &report);
  }();
  if (!stream.ok()) return fail(Status(stream.status().code(), name + ": " + stream.status().message()));
  const std::string& out = args.positional[1];
  MOTION_RETURN_IF_ERROR_CLI(
      write_output(out, std::string_view(reinterpret_cast<const char*>(stream->data()), stream->size())));
  note(name + ": " + std::to_string(clip->frames) + " frames encoded into " + std::to_string(stream->size()) +
       " bytes (" + (is_stdio(out) ? std::string("<stdout>") : out) + ")");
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
  if (is_stdio(out)) {  // the stream has stdout: the report goes to stderr
    if (verbosity() != Verbosity::kQuiet) std::fprintf(stderr, "%s\n", j.str().c_str());
    return 0;
  }
  Status s = write_stdout(j.str() + "\n");
  return s.ok() ? 0 : fail(s);
}

}  // namespace motion::cli
