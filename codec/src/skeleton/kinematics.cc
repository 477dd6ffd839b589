// Forward kinematics: local and world transforms, positions, height.
#include "motion/kinematics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace motion {

Eigen::Matrix3d axis_rotation(int axis, double degrees) {
  const double r = degrees * (std::numbers::pi / 180.0);
  const double c = std::cos(r);
  const double s = std::sin(r);
  Eigen::Matrix3d m;
  switch (axis) {
    case 0: m << 1, 0, 0, 0, c, -s, 0, s, c; break;
    case 1: m << c, 0, s, 0, 1, 0, -s, 0, c; break;
    default: m << c, -s, 0, s, c, 0, 0, 0, 1; break;
  }
  return m;
}

Eigen::Matrix3d local_rotation(const Node& node, const double* row) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (std::size_t i = 0; i < node.channels.size(); ++i) {
    Channel c = node.channels[i];
    if (is_rotation(c)) r = r * axis_rotation(channel_axis(c), row[node.first_channel + static_cast<int>(i)]);
  }
  return r;
}

Eigen::Vector3d local_translation(const Node& node, const double* row, PositionRule rule) {
  Eigen::Vector3d t = node.offset;
  for (std::size_t i = 0; i < node.channels.size(); ++i) {
    Channel c = node.channels[i];
    if (!is_position(c)) continue;
    double v = row[node.first_channel + static_cast<int>(i)];
    if (rule == PositionRule::kReplace) {
      t[channel_axis(c)] = v;
    } else {
      t[channel_axis(c)] += v;
    }
  }
  return t;
}

void world_transforms(const Skeleton& sk, const double* row, PositionRule rule, std::vector<Transform>* out) {
  out->resize(static_cast<std::size_t>(sk.node_count()));
  for (std::size_t i = 0; i < sk.nodes.size(); ++i) {
    const Node& n = sk.nodes[i];
    Transform& w = (*out)[i];
    Eigen::Vector3d t = local_translation(n, row, rule);
    Eigen::Matrix3d r = local_rotation(n, row);
    if (n.parent < 0) {
      w.rotation = r;
      w.translation = t;
    } else {
      const Transform& p = (*out)[static_cast<std::size_t>(n.parent)];
      w.rotation = p.rotation * r;
      w.translation = p.translation + p.rotation * t;
    }
  }
}

std::vector<Eigen::Vector3d> world_positions(const Clip& clip, int frame) {
  std::vector<Transform> w;
  world_transforms(clip.skeleton, clip.frame(frame), clip.position_rule, &w);
  std::vector<Eigen::Vector3d> p(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) p[i] = w[i].translation;
  return p;
}

StatusOr<std::vector<Eigen::Vector3d>> world_positions(const Clip& clip, int from, int to) {
  if (from < 0 || to >= clip.frames || from > to) {
    return Status(ErrorCode::kInvalidArgument, "frame range " + std::to_string(from) + ".." + std::to_string(to) +
                                                   " is outside the clip's frames 0.." +
                                                   std::to_string(clip.frames - 1));
  }
  const std::size_t nodes = static_cast<std::size_t>(clip.skeleton.node_count());
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(to - from + 1) * nodes);
  std::vector<Transform> w;
  for (int f = from; f <= to; ++f) {
    world_transforms(clip.skeleton, clip.frame(f), clip.position_rule, &w);
    for (std::size_t i = 0; i < nodes; ++i) out[static_cast<std::size_t>(f - from) * nodes + i] = w[i].translation;
  }
  return out;
}

double skeleton_height(const Clip& clip) {
  if (clip.frames < 1 || clip.skeleton.node_count() == 0) return 0.0;
  std::vector<Eigen::Vector3d> p = world_positions(clip, 0);
  double lo = p[0].y();
  double hi = p[0].y();
  for (const Eigen::Vector3d& v : p) {
    lo = std::min(lo, v.y());
    hi = std::max(hi, v.y());
  }
  return hi - lo;
}

}  // namespace motion
