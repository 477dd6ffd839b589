// motion info FILE: one JSON object describing a clip.
#include "cli.h"
#include "motion/json_writer.h"
#include "motion/kinematics.h"

namespace motion::cli {

int run_info(const Args& args) {
  StatusOr<Clip> clip = load_bvh(args, args.positional[0]);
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
