// motion trajectory IN.mot JOINT [--from A] [--to B]: CSV frame,x,y,z
#include <charconv>

#include "cli.h"
#include "motion/codec.h"

namespace motion::cli {

int run_trajectory(const Args& args) {
  StatusOr<std::string> data = read_file(args.positional[0]);
  if (!data.ok()) return fail(data.status());
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(data->data());
  StatusOr<StreamInfo> info = read_stream_info(bytes, data->size());
  if (!info.ok()) return fail(Status(info.status().code(), args.positional[0] + ": " + info.status().message()));
  const int node = info->skeleton.find(args.positional[1]);
  if (node < 0) return fail(Status(ErrorCode::kInvalidArgument, args.positional[0] + ": no joint named '" + args.positional[1] + "'"));
  int from = 0;
  int to = 0;
  std::string error;
  if (!parse_frame_option(args, "--from", 0, &from, &error) ||
      !parse_frame_option(args, "--to", info->frames - 1, &to, &error)) {
    return fail(Status(ErrorCode::kInvalidArgument, error));
  }
  StatusOr<std::vector<Eigen::Vector3d>> p = decode_trajectory(bytes, data->size(), node, from, to);
  if (!p.ok()) return fail(Status(p.status().code(), args.positional[0] + ": " + p.status().message()));
  std::string out = "frame,x,y,z\n";
  char buf[32];
  for (std::size_t i = 0; i < p->size(); ++i) {
    out += std::to_string(from + static_cast<int>(i));
    for (int a = 0; a < 3; ++a) {
      auto r = std::to_chars(buf, buf + sizeof buf, (*p)[i][a]);
      out += ',';
      out.append(buf, r.ptr);
    }
    out += '\n';
  }
  Status s = write_stdout(out);
  return s.ok() ? 0 : fail(s);
}

}  // namespace motion::cli
