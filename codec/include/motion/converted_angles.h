// The paper's converted angle format (section 3.2; docs/method.md#converted-angles).
//
// Each joint's rotation becomes (theta, phi, psi):
//   theta, phi  spherical angles of the joint's primary link direction in world
//               coordinates, d = W_j * u0, in a per-joint basis whose pole is
//               `pole_axis` (d = sin(theta)cos(phi) e1 + sin(theta)sin(phi) e2
//               + cos(theta) e3, with e3 = pole, (e1, e2, e3) right-handed);
//   psi         the twist about the link: W_j = Twist(d, psi) * Swing(W_parent u0 -> d) * W_parent.
// All three in radians, unwrapped over time (no jump of 2 pi between frames).
//
// Joints whose link direction is undefined (no child with a non-zero OFFSET),
// or whose rotation channels are not three distinct axes, fall back to their
// own Euler channel values (kind kEuler, degrees, as in the file).
//
// The conversion is closed loop: each joint's psi is computed against the
// parent rotation that the inverse conversion will rebuild, so errors do not
// accumulate down a chain and Euler -> converted -> Euler returns every world
// rotation to ~1e-14 (the corpus's worst is 2e-14). The swing is the minimal
// rotation; when W_parent u0 and d are antiparallel it turns 180 degrees about
// W_parent u0 x (the world axis least aligned with it).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "motion/export.h"
#include "motion/skeleton.h"
#include "motion/status.h"
#include "motion/wire_ids.h"

MOTION_API_BEGIN
namespace motion {

struct JointAngleSpec {
  int node = -1;  // index into Skeleton::nodes (a joint, never an End Site)
  AngleKind kind = AngleKind::kEuler;
  int primary_child = -1;                         // the child node whose link is u0 (kSwingTwist)
  Eigen::Vector3d u0 = Eigen::Vector3d::UnitX();  // unit rest direction of that link
  int pole_axis = 1;                              // 0, 1, 2: world X, Y or Z is the spherical pole
  int rotation_channels = 0;                      // how many rotation channels the joint has
};

// The layout of a converted clip: one spec per joint (End Sites excluded), in node order.
struct AngleLayout {
  std::vector<JointAngleSpec> joints;
};

// Converted motion: per frame, per joint, three values (kEuler joints with
// fewer than three rotation channels leave the rest 0). Position channels are
// kept separately, as parsed.
struct ConvertedClip {
  AngleLayout layout;
  int frames = 0;
  std::vector<double> angles;     // frames x joints x 3
  std::vector<double> positions;  // frames x (position channels of the skeleton), file order

  double* at(int frame, int joint) {
    return angles.data() +
           (static_cast<std::size_t>(frame) * layout.joints.size() + static_cast<std::size_t>(joint)) * 3;
  }
  const double* at(int frame, int joint) const {
    return angles.data() +
           (static_cast<std::size_t>(frame) * layout.joints.size() + static_cast<std::size_t>(joint)) * 3;
  }
};

// Chooses each joint's kind, primary child, u0 and pole axis from the skeleton
// and the clip's motion (the pole is the world axis least aligned with the
// link's mean world direction). Deterministic.
AngleLayout choose_angle_layout(const Clip& clip);

// Euler channels -> converted format under `layout` (from choose_angle_layout).
// Fails with kInvalidArgument when the layout does not fit the clip's skeleton.
StatusOr<ConvertedClip> to_converted(const Clip& clip, const AngleLayout& layout);

// Converted format -> Euler channel values in each joint's own channel order,
// written into `clip` (whose skeleton, frames and position rule must match).
// Each frame's Euler angles are chosen near the previous frame's (unwrapped);
// frame 0 gets the principal ones (middle angle in [-90, 90]). kInvalidArgument
// when the skeleton, frame count or array sizes do not match.
Status from_converted(const ConvertedClip& converted, Clip* clip);

// The pieces from_converted is made of, for codecs that rebuild joint by joint
// (IKBP): the same arithmetic, so encoder and decoder agree bit for bit.
//
// d(theta, phi) in the joint's spherical basis (pole = axis 0, 1 or 2).
Eigen::Vector3d link_direction(double theta, double phi, int pole);
// theta in [0, pi] and phi (unwrapped within pi of prev_phi) of direction d.
void direction_angles(const Eigen::Vector3d& d, int pole, double prev_phi, double* theta, double* phi);
// The twist psi that, with (theta, phi) and the parent's rebuilt world rotation,
// rebuilds world rotation `world` as closely as a rotation with that link
// direction can (what to_converted computes, against any parent).
double closed_loop_twist(const JointAngleSpec& spec, const Eigen::Matrix3d& parent_world, double theta, double phi,
                         const Eigen::Matrix3d& world);
// A joint's rebuilt world rotation from its converted angles (or Euler values
// for kEuler) and its parent's rebuilt world rotation.
Eigen::Matrix3d rebuild_joint_rotation(const Node& node, const JointAngleSpec& spec,
                                       const Eigen::Matrix3d& parent_world, const double* angles);

// Euler angles (degrees) of rotation `r` for the rotation-channel axes
// `axes[0..2]` (three distinct axes, 0/1/2 = X/Y/Z), so that
// axis_rotation(axes[0], a0) * axis_rotation(axes[1], a1) * axis_rotation(axes[2], a2) == r.
// Of the equivalent solutions, returns the one nearest `near` (degrees) when given.
Eigen::Vector3d euler_from_matrix(const Eigen::Matrix3d& r, const int axes[3], const double* near = nullptr);

}  // namespace motion
MOTION_API_END
