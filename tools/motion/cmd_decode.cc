// motion decode IN.mot OUT.bvh [--from A] [--to B] [--level L]
#include "cli.h"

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
  if (!parse_frame_option(args, "--level", 0, &level, &error)) return fail(Status(ErrorCode::kInvalidArgument, error));
  StatusOr<Clip> clip = decode_stream_level(s->data(), s->size(), level, from, to);
  if (!clip.ok()) return fail(at_path(path, clip.status()));
  MOTION_RETURN_IF_ERROR_CLI(write_bvh_file(*clip, args.positional[1]));
  return 0;
}

}  // namespace motion::cli
