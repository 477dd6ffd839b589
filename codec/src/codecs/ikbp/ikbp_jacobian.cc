#include "codecs/ikbp/ikbp_jacobian.h"

#include <algorithm>

#include "motion/converted_angles.h"
#include "motion/kinematics.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

// The angle change of the forward differences (radians): about sqrt(machine
// epsilon), where truncation and rounding errors balance.
constexpr double kDelta = 1e-7;

}  // namespace

void pose_nodes(const TrackModel& m, const double* row, const double* angles, int first, int end, FramePose* pose) {
  const Skeleton& sk = m.skeleton;
  for (int i = first; i < end; ++i) {
    const Node& node = sk.nodes[at(i)];
    const Eigen::Matrix3d wp = node.parent < 0 ? Eigen::Matrix3d::Identity() : pose->rotation[at(node.parent)];
    const Eigen::Vector3d t = local_translation(node, row, m.rule);
    pose->position[at(i)] = node.parent < 0 ? t : Eigen::Vector3d(pose->position[at(node.parent)] + wp * t);
    const int j = m.joint_of_node[at(i)];
    pose->rotation[at(i)] = j < 0 ? wp : rebuild_joint_rotation(node, m.layout.joints[at(j)], wp, angles + 3 * at(j));
  }
}

std::vector<double> tip_jacobian(const TrackModel& m, const double* row, std::vector<double>& angles,
                                 const FramePose& pose) {
  const std::size_t n = 3 * m.chain_vars.size();
  std::vector<double> jac(3 * m.tips.size() * n, 0.0);
  FramePose moved = pose;
  for (std::size_t v = 0; v < m.chain_vars.size(); ++v) {
    const int j = m.chain_vars[v];
    const int first = m.layout.joints[at(j)].node;
    const int end = m.subtree_end[at(first)];
    for (std::size_t c = 0; c < 3; ++c) {
      double& a = angles[3 * at(j) + c];
      const double keep = a;
      a = keep + kDelta;
      pose_nodes(m, row, angles.data(), first, end, &moved);
      a = keep;
      for (std::size_t k = 0; k < m.tips.size(); ++k) {
        const int tip = m.tips[k];
        if (tip < first || tip >= end) continue;
        for (std::size_t x = 0; x < 3; ++x)
          jac[(3 * k + x) * n + 3 * v + c] = (moved.position[at(tip)][x] - pose.position[at(tip)][x]) / kDelta;
      }
    }
    // Back to the unmoved pose for the next variable.
    std::copy(pose.position.begin() + first, pose.position.begin() + end, moved.position.begin() + first);
    std::copy(pose.rotation.begin() + first, pose.rotation.begin() + end, moved.rotation.begin() + first);
  }
  return jac;
}

}  // namespace motion::codecs
