// Euler channels <-> the converted angle format (theta, phi, psi).
#include "motion/converted_angles.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "motion/kinematics.h"

namespace motion {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// |a x d| below this: a and d are treated as (anti)parallel.
constexpr double kParallel = 1e-12;

std::size_t at(int i) { return static_cast<std::size_t>(i); }

// The axes of the node's rotation channels, in order; returns how many there are.
int rotation_axes(const Node& node, std::array<int, 3>* axes) {
  int n = 0;
  for (Channel c : node.channels) {
    if (!is_rotation(c)) continue;
    if (n < 3) (*axes)[at(n)] = channel_axis(c);
    ++n;
  }
  return n;
}

bool three_distinct_axes(const Node& node) {
  std::array<int, 3> a{};
  return rotation_axes(node, &a) == 3 && a[0] != a[1] && a[1] != a[2] && a[0] != a[2];
}

// The first child (joint or End Site) with a non-zero OFFSET, or -1.
int first_linked_child(const Skeleton& sk, const Node& node) {
  for (int c : node.children) {
    if (!sk.nodes[at(c)].offset.isZero(0.0)) return c;
  }
  return -1;
}

std::string joint_label(const Skeleton& sk, int node) {
  return "joint " + std::to_string(node) + " ('" + sk.nodes[at(node)].name + "')";
}

Status invalid(const std::string& message) { return Status(ErrorCode::kInvalidArgument, message); }

Status check_spec(const Skeleton& sk, const JointAngleSpec& spec) {
  const Node& node = sk.nodes[at(spec.node)];
  const std::string label = joint_label(sk, spec.node);
  std::array<int, 3> axes{};
  const int rotations = rotation_axes(node, &axes);
  if (spec.rotation_channels != rotations) {
    return invalid("angle layout: " + label + " has " + std::to_string(rotations) +
                   " rotation channels, the layout says " + std::to_string(spec.rotation_channels));
  }
  if (rotations > 3) return invalid("angle layout: " + label + " has more than 3 rotation channels");
  if (node.parent >= spec.node) return invalid("angle layout: " + label + " comes before its parent");
  if (spec.kind == AngleKind::kEuler) return Status::ok_status();
  if (spec.kind != AngleKind::kSwingTwist) return invalid("angle layout: " + label + " has an unknown angle kind");
  if (!three_distinct_axes(node))
    return invalid("angle layout: " + label + " needs 3 distinct rotation axes for swing-twist");
  if (std::find(node.children.begin(), node.children.end(), spec.primary_child) == node.children.end()) {
    return invalid("angle layout: the primary child of " + label + " is not one of its children");
  }
  if (!spec.u0.allFinite() || std::abs(spec.u0.norm() - 1.0) > 1e-9)
    return invalid("angle layout: u0 of " + label + " is not a unit vector");
  if (spec.pole_axis < 0 || spec.pole_axis > 2)
    return invalid("angle layout: the pole axis of " + label + " is not 0, 1 or 2");
  return Status::ok_status();
}

// The layout has one valid spec per joint of `sk`, in node order.
Status check_layout(const Skeleton& sk, const AngleLayout& layout) {
  if (layout.joints.size() != at(sk.joint_count())) {
    return invalid("angle layout has " + std::to_string(layout.joints.size()) + " joints, the skeleton has " +
                   std::to_string(sk.joint_count()));
  }
  std::size_t k = 0;
  for (int i = 0; i < sk.node_count(); ++i) {
    if (sk.nodes[at(i)].is_end_site) continue;
    const JointAngleSpec& spec = layout.joints[k];
    if (spec.node != i) {
      return invalid("angle layout entry " + std::to_string(k) + " is node " + std::to_string(spec.node) +
                     ", expected " + joint_label(sk, i));
    }
    MOTION_RETURN_IF_ERROR(check_spec(sk, spec));
    ++k;
  }
  return Status::ok_status();
}

int position_channel_count(const Skeleton& sk) {
  int n = 0;
  for (const Node& node : sk.nodes) {
    for (Channel c : node.channels) n += is_position(c) ? 1 : 0;
  }
  return n;
}

// x plus the multiple of 2 pi that brings it within pi of prev.
double unwrap(double x, double prev) { return x + kTwoPi * std::round((prev - x) / kTwoPi); }

Eigen::Matrix3d reflection(const Eigen::Vector3d& v) {
  return Eigen::Matrix3d::Identity() - (2.0 / v.squaredNorm()) * (v * v.transpose());
}

// A fixed unit vector perpendicular to a: a x (the world axis least aligned with a).
Eigen::Vector3d perpendicular(const Eigen::Vector3d& a) {
  int k = 0;
  for (int i = 1; i < 3; ++i) k = std::abs(a[i]) < std::abs(a[k]) ? i : k;
  return a.cross(Eigen::Vector3d::Unit(k)).normalized();
}

// The minimal rotation taking unit a to unit d. Half-angle quaternion when the
// angle is below 90 degrees; two reflections (well conditioned near 180) beyond.
Eigen::Matrix3d min_rotation(const Eigen::Vector3d& a, const Eigen::Vector3d& d) {
  const double c = a.dot(d);
  Eigen::Vector3d axis = a.cross(d);
  if (c >= 0.0) {
    return Eigen::Quaterniond(1.0 + c, axis.x(), axis.y(), axis.z()).normalized().toRotationMatrix();
  }
  if (axis.norm() < kParallel) axis = perpendicular(a);
  // H_w maps a to d; H_n (n perpendicular to d, in the plane of a and d) keeps d.
  Eigen::Vector3d n = d.cross(axis);
  n -= n.dot(d) * d;
  return reflection(n) * reflection(a - d);
}

struct Swing {
  Eigen::Vector3d d;  // the rebuilt link direction d'
  Eigen::Matrix3d s;  // minimal rotation from W'_parent u0 to d'
};

// Shared by encoder and decoder: the swing of a joint from its stored (theta, phi).
Swing swing_to(const Eigen::Matrix3d& wp, const JointAngleSpec& spec, double theta, double phi) {
  Swing sw;
  sw.d = link_direction(theta, phi, spec.pole_axis);
  sw.s = min_rotation(wp * spec.u0, sw.d);
  return sw;
}

// Shared by encoder and decoder: W' = Twist(d', psi) * S' * W'_parent.
Eigen::Matrix3d twisted(const Swing& sw, double psi, const Eigen::Matrix3d& wp) {
  return Eigen::AngleAxisd(psi, sw.d).toRotationMatrix() * sw.s * wp;
}

// The twist angle of rotation m about unit axis d (swing-twist decomposition).
double twist_angle(const Eigen::Matrix3d& m, const Eigen::Vector3d& d) {
  const Eigen::Quaterniond q(m);
  return 2.0 * std::atan2(q.vec().dot(d), q.w());
}

// Product of the node's rotation channels, with values v[0..] in channel order.
Eigen::Matrix3d euler_local(const Node& node, const double* v) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  int n = 0;
  for (Channel c : node.channels) {
    if (is_rotation(c)) r = r * axis_rotation(channel_axis(c), v[n++]);
  }
  return r;
}

// Rotation channel values of a frame row, in order, into out[0..] (rest 0).
void read_rotations(const Node& node, const double* row, double* out) {
  out[0] = out[1] = out[2] = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < node.channels.size(); ++i) {
    if (is_rotation(node.channels[i])) out[n++] = row[node.first_channel + static_cast<int>(i)];
  }
}

void write_rotations(const Node& node, const double* in, double* row) {
  int n = 0;
  for (std::size_t i = 0; i < node.channels.size(); ++i) {
    if (is_rotation(node.channels[i])) row[node.first_channel + static_cast<int>(i)] = in[n++];
  }
}

Eigen::Matrix3d parent_world(const Node& node, const std::vector<Eigen::Matrix3d>& rebuilt) {
  return node.parent < 0 ? Eigen::Matrix3d::Identity() : rebuilt[at(node.parent)];
}

// One joint of one frame, Euler -> converted; returns the rebuilt W'_j.
Eigen::Matrix3d convert_joint(const Node& node, const JointAngleSpec& spec, const Eigen::Matrix3d& w,
                              const Eigen::Matrix3d& wp, const double* row, const double* prev, double* out) {
  if (spec.kind == AngleKind::kEuler) {
    read_rotations(node, row, out);
    return wp * euler_local(node, out);
  }
  direction_angles(w * spec.u0, spec.pole_axis, prev[1], &out[0], &out[1]);
  const Swing sw = swing_to(wp, spec, out[0], out[1]);
  out[2] = unwrap(twist_angle(w * wp.transpose() * sw.s.transpose(), sw.d), prev[2]);
  return twisted(sw, out[2], wp);
}

}  // namespace

// d(theta, phi) in the basis e1 = axis pole+1, e2 = axis pole+2, e3 = pole.
Eigen::Vector3d link_direction(double theta, double phi, int pole) {
  const double st = std::sin(theta);
  Eigen::Vector3d d;
  d[pole] = std::cos(theta);
  d[(pole + 1) % 3] = st * std::cos(phi);
  d[(pole + 2) % 3] = st * std::sin(phi);
  return d.normalized();
}

void direction_angles(const Eigen::Vector3d& d, int pole, double prev_phi, double* theta, double* phi) {
  const double x = d[(pole + 1) % 3];
  const double y = d[(pole + 2) % 3];
  *theta = std::atan2(std::hypot(x, y), d[pole]);
  *phi = unwrap(std::atan2(y, x), prev_phi);
}

double closed_loop_twist(const JointAngleSpec& spec, const Eigen::Matrix3d& wp, double theta, double phi,
                         const Eigen::Matrix3d& w) {
  const Swing sw = swing_to(wp, spec, theta, phi);
  return twist_angle(w * wp.transpose() * sw.s.transpose(), sw.d);
}

Eigen::Matrix3d rebuild_joint_rotation(const Node& node, const JointAngleSpec& spec, const Eigen::Matrix3d& wp,
                                       const double* angles) {
  if (spec.kind == AngleKind::kEuler) return wp * euler_local(node, angles);
  return twisted(swing_to(wp, spec, angles[0], angles[1]), angles[2], wp);
}

AngleLayout choose_angle_layout(const Clip& clip) {
  const Skeleton& sk = clip.skeleton;
  AngleLayout layout;
  for (int i = 0; i < sk.node_count(); ++i) {
    const Node& node = sk.nodes[at(i)];
    if (node.is_end_site) continue;
    JointAngleSpec spec;
    spec.node = i;
    std::array<int, 3> axes{};
    spec.rotation_channels = rotation_axes(node, &axes);
    const int child = first_linked_child(sk, node);
    if (three_distinct_axes(node) && child >= 0) {
      spec.kind = AngleKind::kSwingTwist;
      spec.primary_child = child;
      spec.u0 = sk.nodes[at(child)].offset.normalized();
    }
    layout.joints.push_back(spec);
  }
  // Pole: the world axis least aligned with the mean link direction.
  std::vector<Eigen::Vector3d> sum(layout.joints.size(), Eigen::Vector3d::Zero());
  std::vector<Transform> w;
  for (int f = 0; f < clip.frames; ++f) {
    world_transforms(sk, clip.frame(f), clip.position_rule, &w);
    for (std::size_t k = 0; k < layout.joints.size(); ++k)
      sum[k] += w[at(layout.joints[k].node)].rotation * layout.joints[k].u0;
  }
  for (std::size_t k = 0; k < layout.joints.size(); ++k) {
    if (layout.joints[k].kind != AngleKind::kSwingTwist) continue;
    int pole = 0;
    for (int a = 1; a < 3; ++a) pole = std::abs(sum[k][a]) < std::abs(sum[k][pole]) ? a : pole;
    layout.joints[k].pole_axis = pole;
  }
  return layout;
}

StatusOr<ConvertedClip> to_converted(const Clip& clip, const AngleLayout& layout) {
  const Skeleton& sk = clip.skeleton;
  MOTION_RETURN_IF_ERROR(check_layout(sk, layout));
  if (clip.frames < 0 || clip.values.size() != at(clip.frames) * at(clip.channel_count())) {
    return invalid("clip has " + std::to_string(clip.values.size()) + " values, expected frames x channels");
  }
  ConvertedClip out;
  out.layout = layout;
  out.frames = clip.frames;
  out.angles.assign(at(clip.frames) * layout.joints.size() * 3, 0.0);
  out.positions.reserve(at(clip.frames) * at(position_channel_count(sk)));
  const double zero[3] = {0.0, 0.0, 0.0};
  std::vector<Transform> w;
  std::vector<Eigen::Matrix3d> rebuilt(at(sk.node_count()), Eigen::Matrix3d::Identity());
  for (int f = 0; f < clip.frames; ++f) {
    const double* row = clip.frame(f);
    world_transforms(sk, row, clip.position_rule, &w);
    for (std::size_t k = 0; k < layout.joints.size(); ++k) {
      const JointAngleSpec& spec = layout.joints[k];
      const Node& node = sk.nodes[at(spec.node)];
      const double* prev = f > 0 ? out.at(f - 1, static_cast<int>(k)) : zero;
      rebuilt[at(spec.node)] = convert_joint(node, spec, w[at(spec.node)].rotation, parent_world(node, rebuilt), row,
                                             prev, out.at(f, static_cast<int>(k)));
    }
    for (const Node& node : sk.nodes) {
      for (std::size_t i = 0; i < node.channels.size(); ++i) {
        if (is_position(node.channels[i])) out.positions.push_back(row[node.first_channel + static_cast<int>(i)]);
      }
    }
  }
  return out;
}

Status from_converted(const ConvertedClip& converted, Clip* clip) {
  const Skeleton& sk = clip->skeleton;
  const AngleLayout& layout = converted.layout;
  MOTION_RETURN_IF_ERROR(check_layout(sk, layout));
  if (converted.frames != clip->frames || converted.frames < 0) {
    return invalid("converted clip has " + std::to_string(converted.frames) + " frames, the clip " +
                   std::to_string(clip->frames));
  }
  const std::size_t frames = at(converted.frames);
  if (converted.angles.size() != frames * layout.joints.size() * 3 ||
      converted.positions.size() != frames * at(position_channel_count(sk))) {
    return invalid("converted clip: angle or position arrays do not match its frames and skeleton");
  }
  clip->values.assign(frames * at(clip->channel_count()), 0.0);
  std::vector<Eigen::Matrix3d> rebuilt(at(sk.node_count()), Eigen::Matrix3d::Identity());
  std::size_t pos = 0;
  for (int f = 0; f < converted.frames; ++f) {
    double* row = clip->frame(f);
    for (std::size_t k = 0; k < layout.joints.size(); ++k) {
      const JointAngleSpec& spec = layout.joints[k];
      const Node& node = sk.nodes[at(spec.node)];
      const double* angles = converted.at(f, static_cast<int>(k));
      const Eigen::Matrix3d wp = parent_world(node, rebuilt);
      rebuilt[at(spec.node)] = rebuild_joint_rotation(node, spec, wp, angles);
      if (spec.kind == AngleKind::kEuler) {
        write_rotations(node, angles, row);
        continue;
      }
      std::array<int, 3> axes{};
      rotation_axes(node, &axes);
      double prev[3];
      if (f > 0) read_rotations(node, clip->frame(f - 1), prev);
      const Eigen::Vector3d e =
          euler_from_matrix(wp.transpose() * rebuilt[at(spec.node)], axes.data(), f > 0 ? prev : nullptr);
      write_rotations(node, e.data(), row);
    }
    for (const Node& node : sk.nodes) {
      for (std::size_t i = 0; i < node.channels.size(); ++i) {
        if (is_position(node.channels[i])) row[node.first_channel + static_cast<int>(i)] = converted.positions[pos++];
      }
    }
  }
  return Status::ok_status();
}

}  // namespace motion
