#include "tracks/fk_compensation.h"

namespace motion::codecs {

bool aim_link(const JointAngleSpec& spec, const Eigen::Vector3d& from, const Eigen::Vector3d& t,
              const std::vector<Transform>& world, double prev_phi, double* theta, double* phi) {
  if (!(t.norm() > 0) || t.normalized().cross(spec.u0).norm() > 0.05) return false;
  const Eigen::Vector3d to = world[static_cast<std::size_t>(spec.primary_child)].translation - from;
  if (!(to.norm() > 0)) return false;
  const Eigen::Vector3d d =
      to.normalized() + world[static_cast<std::size_t>(spec.node)].rotation * (spec.u0 - t.normalized());
  if (!(d.norm() > 0)) return false;
  direction_angles(d.normalized(), spec.pole_axis, prev_phi, theta, phi);
  return true;
}

}  // namespace motion::codecs
