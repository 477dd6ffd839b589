// motion thumbnail IN OUT.png [--poses N] [--view front|side|top] [--width W] [--height H] [--level L]
// [--joints]: a filmstrip of N evenly spaced poses (filmstrip.h) from a BVH file or a stream.
#include <charconv>

#include "cli_io.h"
#include "filmstrip.h"
#include "viewer_commands.h"

namespace motion::cli {
namespace {

// A clip from a BVH file or a stream (at wavelet level --level), from a file or from
// stdin for "-": a stream by its magic (as `motion info` tells them apart), else BVH
// text with BVH's errors.
StatusOr<Clip> load_clip(const Args& args, const std::string& path) {
  MOTION_ASSIGN_OR_RETURN(std::string bytes, read_input(path));
  if (bytes.compare(0, 4, "MOTN") != 0) return parse_bvh_text(args, input_name(path), bytes);
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  StatusOr<StreamInfo> info = read_stream_info(data, bytes.size());
  if (!info.ok()) return at_path(input_name(path), info.status());
  int level = 0;
  std::string error;
  if (!parse_frame_option(args, "--level", 0, &level, &error)) return Status(ErrorCode::kInvalidArgument, error);
  StatusOr<Clip> clip = decode_stream_level(data, bytes.size(), level, 0, info->frames - 1);
  if (!clip.ok()) return at_path(input_name(path), clip.status());
  return clip;
}

std::string joints_csv(const Clip& clip, const std::vector<DrawnJoint>& drawn) {
  std::string out = "pose,frame,joint,x,y\n";
  for (const DrawnJoint& d : drawn) {
    char buf[64];
    out += std::to_string(d.pose) + "," + std::to_string(d.frame) + "," +
           clip.skeleton.nodes[static_cast<std::size_t>(d.node)].name;
    for (double v : {d.x, d.y}) {
      auto r = std::to_chars(buf, buf + sizeof buf, v);
      out += ",";
      out.append(buf, r.ptr);
    }
    out += "\n";
  }
  return out;
}

}  // namespace

int run_thumbnail(const Args& args) {
  FilmstripOptions o;
  std::string error;
  if (!parse_frame_option(args, "--poses", o.poses, &o.poses, &error) ||
      !parse_frame_option(args, "--width", o.width, &o.width, &error) ||
      !parse_frame_option(args, "--height", o.height, &o.height, &error))
    return fail(Status(ErrorCode::kInvalidArgument, error));
  if (!parse_filmstrip_view(args.get("--view", "front"), &o.view))
    return fail(Status(ErrorCode::kInvalidArgument, "--view must be front, side or top"));
  StatusOr<Clip> clip = load_clip(args, args.positional[0]);
  if (!clip.ok()) return fail(clip.status());
  std::vector<DrawnJoint> drawn;
  StatusOr<std::vector<std::uint8_t>> png = draw_filmstrip(*clip, o, &drawn);
  if (!png.ok()) return fail(png.status());
  MOTION_RETURN_IF_ERROR_CLI(
      write_output(args.positional[1], std::string_view(reinterpret_cast<const char*>(png->data()), png->size())));
  if (args.has("--joints")) MOTION_RETURN_IF_ERROR_CLI(write_stdout(joints_csv(*clip, drawn)));
  return 0;
}

}  // namespace motion::cli
