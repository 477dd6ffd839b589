// motion decode IN.mot OUT.bvh [--from A] [--to B] [--level L] [--layer Q] [--precision N]
#include "cli.h"
#include "cli_io.h"

namespace motion::cli {

int run_decode(const Args& args) {
  const std::string& path = args.positional[0];
  StatusOr<LoadedStream> s = load_stream(path);
  if (!s.ok()) return fail(s.status());
  int from = 0;
  int to = 0;
  int level = 0;
  std::string error;
  MOTION_RETURN_IF_ERROR_CLI(parse_range(args, s->info.frames, &from, &to));
  int layer = kFullQuality;
  if (!parse_frame_option(args, "--level", 0, &level, &error) ||
      !parse_count_option(args, "--layer", "a layer number", kFullQuality, &layer, &error)) {
    return fail(Status(ErrorCode::kInvalidArgument, error));
  }
  StatusOr<Clip> clip = decode_stream_level(s->data(), s->size(), level, from, to, layer);
  if (!clip.ok()) return fail(at_path(path, clip.status()));
  const BvhPrecision precision = output_precision(args, s->info, *clip);
  note(input_name(path) + ": " + mode_name(s->info.mode) + " stream; values printed with " + precision_text(precision));
  MOTION_RETURN_IF_ERROR_CLI(write_output(args.positional[1], format_bvh(*clip, precision)));
  return 0;
}

}  // namespace motion::cli
