// Position and angle errors between two clips of one skeleton.
#include "motion/metrics.h"

#include <algorithm>
#include <cmath>

#include "motion/kinematics.h"

namespace motion {

StatusOr<ErrorReport> compare_clips(const Clip& original, const Clip& decoded, double shell) {
  if (!original.skeleton.same_as(decoded.skeleton)) {
    return Status(ErrorCode::kSkeletonMismatch, "the two clips have different skeletons");
  }
  if (original.frames != decoded.frames) {
    return Status(ErrorCode::kSkeletonMismatch, "the clips have " + std::to_string(original.frames) + " and " +
                                                    std::to_string(decoded.frames) + " frames");
  }
  const Skeleton& sk = original.skeleton;
  const std::size_t nodes = static_cast<std::size_t>(sk.node_count());
  ErrorReport r;
  r.frames = original.frames;
  r.per_node.resize(nodes);
  r.max_node = nodes > 0 ? 0 : -1;
  for (std::size_t i = 0; i < nodes; ++i) r.per_node[i].node = static_cast<int>(i);
  r.frame_max_position_error.assign(static_cast<std::size_t>(original.frames), 0.0);
  r.frame_mean_position_error.assign(static_cast<std::size_t>(original.frames), 0.0);
  std::vector<Transform> wa;
  std::vector<Transform> wb;
  double angle_sum = 0.0;
  std::size_t angle_count = 0;
  for (int f = 0; f < original.frames; ++f) {
    world_transforms(sk, original.frame(f), original.position_rule, &wa);
    world_transforms(sk, decoded.frame(f), decoded.position_rule, &wb);
    double& frame_max = r.frame_max_position_error[static_cast<std::size_t>(f)];
    double frame_sum = 0.0;
    for (std::size_t i = 0; i < nodes; ++i) {
      double e = (wa[i].translation - wb[i].translation).norm();
      frame_sum += e;
      frame_max = std::max(frame_max, e);
      NodeError& ne = r.per_node[i];
      ne.mean_position_error += e;
      if (e > ne.max_position_error) {
        ne.max_position_error = e;
        ne.max_frame = f;
      }
      if (e > r.max_position_error) {
        r.max_position_error = e;
        r.max_frame = f;
        r.max_node = static_cast<int>(i);
      }
    }
    if (nodes > 0) r.frame_mean_position_error[static_cast<std::size_t>(f)] = frame_sum / static_cast<double>(nodes);
    if (shell > 0) {
      for (std::size_t i = 0; i < nodes; ++i) {
        if (sk.nodes[i].is_end_site) continue;
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d pa = wa[i].translation + shell * wa[i].rotation.col(k);
          const Eigen::Vector3d pb = wb[i].translation + shell * wb[i].rotation.col(k);
          const double e = (pa - pb).norm();
          r.max_shell_error = std::max(r.max_shell_error, e);
          r.per_node[i].max_shell_error = std::max(r.per_node[i].max_shell_error, e);
        }
      }
    }
    const double* a = original.frame(f);
    const double* b = decoded.frame(f);
    for (const Node& n : sk.nodes) {
      for (std::size_t c = 0; c < n.channels.size(); ++c) {
        if (!is_rotation(n.channels[c])) continue;
        std::size_t k = static_cast<std::size_t>(n.first_channel) + c;
        double d = std::remainder(a[k] - b[k], 360.0);
        angle_sum += std::fabs(d);
        ++angle_count;
      }
    }
  }
  double total = 0.0;
  for (NodeError& ne : r.per_node) {
    total += ne.mean_position_error;
    ne.mean_position_error /= r.frames > 0 ? r.frames : 1;
  }
  const double samples = static_cast<double>(r.frames) * static_cast<double>(nodes);
  r.mean_position_error = samples > 0 ? total / samples : 0.0;
  r.mean_angle_error = angle_count > 0 ? angle_sum / static_cast<double>(angle_count) : 0.0;
  for (int e : sk.end_effectors()) r.end_effectors.push_back(r.per_node[static_cast<std::size_t>(e)]);
  return r;
}

}  // namespace motion
