// motion trajectory IN.mot JOINT [--from A] [--to B]: CSV frame,x,y,z
#include <charconv>

#include "cli.h"

namespace motion::cli {

int run_trajectory(const Args& args) {
  const std::string& path = args.positional[0];
  StatusOr<LoadedStream> s = load_stream(path);
  if (!s.ok()) return fail(s.status());
  const int node = s->info.skeleton.find(args.positional[1]);
  if (node < 0)
    return fail(Status(ErrorCode::kInvalidArgument, path + ": no joint named '" + args.positional[1] + "'"));
  int from = 0;
  int to = 0;
  MOTION_RETURN_IF_ERROR_CLI(parse_range(args, s->info.frames, &from, &to));
  StatusOr<std::vector<Eigen::Vector3d>> p = decode_trajectory(s->data(), s->size(), node, from, to);
  if (!p.ok()) return fail(at_path(path, p.status()));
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
  MOTION_RETURN_IF_ERROR_CLI(write_stdout(out));
  return 0;
}

}  // namespace motion::cli
