// The JSON summaries of `motion info` and motion_info().
#include "motion/info_json.h"

#include "motion/json_writer.h"
#include "motion/kinematics.h"

namespace motion {

std::string stream_info_json(const StreamInfo& info) {
  JsonWriter j;
  j.begin_object();
  j.key("format").value("motion");
  j.key("codec").value(codec_name(info.codec));
  j.key("frames").value(info.frames);
  j.key("frame_time").value(info.frame_time);
  j.key("joints").value(info.skeleton.joint_count());
  j.key("channels").value(info.skeleton.channel_count());
  j.key("segments").value(info.segments);
  j.key("segment_frames").value(info.segment_frames);
  j.key("bytes").value(static_cast<std::int64_t>(info.bytes));
  j.key("header_bytes").value(static_cast<std::int64_t>(info.header_bytes));
  j.key("mode").value(mode_name(info.mode));
  if (info.mode == CodingMode::kStep) j.key("step").value(info.step);
  if (info.mode == CodingMode::kMaxError) {
    j.key("max_error").value(info.max_error);
    j.key("shell").value(info.shell);
    j.key("step").value(info.step);
  }
  j.key("levels").value(info.levels);
  j.key("level_bytes").begin_array();
  for (std::size_t b : info.level_bytes) j.value(static_cast<std::int64_t>(b));
  j.end_array();
  j.key("layers").value(info.layers);
  if (info.layers > 1 || !info.layer_max_error.empty()) {
    j.key("layer_steps").begin_array();
    for (int r : info.layer_steps) j.value(r);
    j.end_array();
    j.key("layer_bytes").begin_array();
    for (const std::vector<std::size_t>& row : info.layer_bytes) {
      j.begin_array();
      for (std::size_t b : row) j.value(static_cast<std::int64_t>(b));
      j.end_array();
    }
    j.end_array();
    for (const auto& [name, table] : {std::pair{"layer_max_error", &info.layer_max_error},
                                      std::pair{"layer_mean_error", &info.layer_mean_error}}) {
      j.key(name).begin_array();
      for (const std::vector<double>& row : *table) {
        j.begin_array();
        for (double e : row) j.value(e);
        j.end_array();
      }
      j.end_array();
    }
  }
  j.key("position_channels").value(position_rule_name(info.position_rule));
  j.end_object();
  return j.str();
}

std::string clip_info_json(const Clip& clip) {
  const Skeleton& sk = clip.skeleton;
  JsonWriter j;
  j.begin_object();
  j.key("format").value("bvh");
  j.key("frames").value(clip.frames);
  j.key("frame_time").value(clip.frame_time);
  j.key("joints").value(sk.joint_count());
  j.key("channels").value(sk.channel_count());
  j.key("end_effectors").begin_array();
  for (int e : sk.end_effectors()) j.value(sk.nodes[static_cast<std::size_t>(e)].name);
  j.end_array();
  j.key("height").value(skeleton_height(clip));
  j.key("position_channels").value(position_rule_name(clip.position_rule));
  j.end_object();
  return j.str();
}

}  // namespace motion
