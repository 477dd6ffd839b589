// motion decode IN.mot OUT.bvh [--from A] [--to B]
#include "cli.h"
#include "motion/codec.h"

namespace motion::cli {

int run_decode(const Args& args) {
  StatusOr<std::string> data = read_file(args.positional[0]);
  if (!data.ok()) return fail(data.status());
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(data->data());
  StatusOr<StreamInfo> info = read_stream_info(bytes, data->size());
  if (!info.ok()) return fail(Status(info.status().code(), args.positional[0] + ": " + info.status().message()));
  int from = 0;
  int to = 0;
  std::string error;
  if (!parse_frame_option(args, "--from", 0, &from, &error) ||
      !parse_frame_option(args, "--to", info->frames - 1, &to, &error)) {
    return fail(Status(ErrorCode::kInvalidArgument, error));
  }
  StatusOr<Clip> clip = decode_stream_range(bytes, data->size(), from, to);
  if (!clip.ok()) return fail(Status(clip.status().code(), args.positional[0] + ": " + clip.status().message()));
  MOTION_RETURN_IF_ERROR_CLI(write_bvh_file(*clip, args.positional[1]));
  return 0;
}

}  // namespace motion::cli
