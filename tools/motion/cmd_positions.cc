// motion positions IN.bvh [--from A] [--to B]: world positions as CSV.
#include <charconv>

#include "cli.h"
#include "motion/kinematics.h"

namespace motion::cli {
namespace {

void append_number(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace

int run_positions(const Args& args) {
  StatusOr<Clip> clip = load_bvh(args, args.positional[0]);
  if (!clip.ok()) return fail(clip.status());
  int from = 0;
  int to = 0;
  MOTION_RETURN_IF_ERROR_CLI(parse_range(args, clip->frames, &from, &to));
  StatusOr<std::vector<Eigen::Vector3d>> p = world_positions(*clip, from, to);
  if (!p.ok()) return fail(at_path(args.positional[0], p.status()));
  const Skeleton& sk = clip->skeleton;
  const std::size_t nodes = static_cast<std::size_t>(sk.node_count());
  std::string out = "frame,joint,x,y,z\n";
  std::size_t k = 0;
  for (int f = from; f <= to; ++f) {
    for (std::size_t i = 0; i < nodes; ++i, ++k) {
      out += std::to_string(f);
      out += ',';
      out += sk.nodes[i].name;
      for (int a = 0; a < 3; ++a) {
        out += ',';
        append_number(out, (*p)[k][a]);
      }
      out += '\n';
    }
    if (out.size() > (1u << 20)) {
      Status s = write_stdout(out);
      if (!s.ok()) return fail(s);
      out.clear();
    }
  }
  Status s = write_stdout(out);
  return s.ok() ? 0 : fail(s);
}

}  // namespace motion::cli
