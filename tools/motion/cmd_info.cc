// motion info FILE: one JSON object describing a clip.
#include "cli.h"
#include "motion/codec.h"
#include "motion/json_writer.h"
#include "motion/kinematics.h"

namespace motion::cli {

namespace {

int stream_info(const std::string& path, const std::string& data) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(data.data());
  StatusOr<StreamInfo> info = read_stream_info(bytes, data.size());
  if (!info.ok()) return fail(at_path(path, info.status()));
  JsonWriter j;
  j.begin_object();
  j.key("format").value("motion");
  j.key("codec").value(codec_name(info->codec));
  j.key("frames").value(info->frames);
  j.key("frame_time").value(info->frame_time);
  j.key("joints").value(info->skeleton.joint_count());
  j.key("channels").value(info->skeleton.channel_count());
  j.key("segments").value(info->segments);
  j.key("segment_frames").value(info->segment_frames);
  j.key("bytes").value(static_cast<std::int64_t>(info->bytes));
  j.key("header_bytes").value(static_cast<std::int64_t>(info->header_bytes));
  j.key("mode").value(mode_name(info->mode));
  if (info->mode == CodingMode::kStep) j.key("step").value(info->step);
  if (info->mode == CodingMode::kMaxError) {
    j.key("max_error").value(info->max_error);
    j.key("shell").value(info->shell);
    j.key("step").value(info->step);
  }
  j.key("position_channels").value(position_rule_name(info->position_rule));
  j.end_object();
  Status s = write_stdout(j.str() + "\n");
  return s.ok() ? 0 : fail(s);
}

}  // namespace

int run_info(const Args& args) {
  StatusOr<std::string> data = read_file(args.positional[0]);
  if (!data.ok()) return fail(data.status());
  if (data->size() >= 4 && data->compare(0, 4, "MOTN") == 0) return stream_info(args.positional[0], *data);
  StatusOr<Clip> clip = parse_bvh_text(args, args.positional[0], *data);
  if (!clip.ok()) return fail(clip.status());
  const Skeleton& sk = clip->skeleton;
  JsonWriter j;
  j.begin_object();
  j.key("format").value("bvh");
  j.key("frames").value(clip->frames);
  j.key("frame_time").value(clip->frame_time);
  j.key("joints").value(sk.joint_count());
  j.key("channels").value(sk.channel_count());
  j.key("end_effectors").begin_array();
  for (int e : sk.end_effectors()) j.value(sk.nodes[static_cast<std::size_t>(e)].name);
  j.end_array();
  j.key("height").value(skeleton_height(*clip));
  j.key("position_channels").value(position_rule_name(clip->position_rule));
  j.end_object();
  Status s = write_stdout(j.str() + "\n");
  return s.ok() ? 0 : fail(s);
}

}  // namespace motion::cli
