// The converted angle format: Euler <-> (theta, phi, psi) round trips on the
// corpus and on small synthetic skeletons, and euler_from_matrix.
#include "motion/converted_angles.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "motion/bvh.h"
#include "motion/kinematics.h"
#include "test_support.h"

namespace {

using motion::AngleKind;
using motion::Channel;
using motion::Clip;
using motion::ConvertedClip;

constexpr double kPi = std::numbers::pi;
const std::vector<Channel> kPos = {Channel::kXposition, Channel::kYposition, Channel::kZposition};

// ---- building clips by hand ------------------------------------------------

int add_joint(Clip* clip, const std::string& name, int parent, const Eigen::Vector3d& offset,
              std::vector<Channel> channels) {
  motion::Node n;
  n.name = name;
  n.parent = parent;
  n.offset = offset;
  n.channels = std::move(channels);
  clip->skeleton.nodes.push_back(n);
  return clip->skeleton.node_count() - 1;
}

int add_end(Clip* clip, int parent, const Eigen::Vector3d& offset) {
  int i = add_joint(clip, clip->skeleton.nodes[static_cast<std::size_t>(parent)].name + "_end", parent, offset, {});
  clip->skeleton.nodes.back().is_end_site = true;
  return i;
}

void finish(Clip* clip, int frames) {
  clip->skeleton.finalize();
  clip->frames = frames;
  clip->frame_time = 1.0 / 30.0;
  clip->values.assign(static_cast<std::size_t>(frames) * static_cast<std::size_t>(clip->channel_count()), 0.0);
}

// The channel values of `node` in frame f.
double* channels_of(Clip* clip, int f, int node) {
  return clip->frame(f) + clip->skeleton.nodes[static_cast<std::size_t>(node)].first_channel;
}

std::vector<Channel> rotations(const std::array<int, 3>& axes) {
  std::vector<Channel> c;
  for (int a : axes) c.push_back(static_cast<Channel>(3 + a));
  return c;
}

std::vector<Channel> concat(std::vector<Channel> a, const std::vector<Channel>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

const std::array<std::array<int, 3>, 6> kOrders = {{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};

std::string order_name(const std::array<int, 3>& axes) {
  std::string s;
  for (int a : axes) s += static_cast<char>('X' + a);
  return s;
}

// ---- round trip measurement ------------------------------------------------

struct RoundTrip {
  double rotation = 0.0;  // max abs world rotation matrix element difference
  double position = 0.0;  // max world position distance
  double jump = 0.0;      // max |phi_t - phi_t-1| or |psi_t - psi_t-1|
  ConvertedClip converted;
  Clip back;
};

RoundTrip round_trip(const Clip& clip) {
  RoundTrip r;
  motion::StatusOr<ConvertedClip> c = motion::to_converted(clip, motion::choose_angle_layout(clip));
  EXPECT_TRUE(c.ok()) << c.status().message();
  if (!c.ok()) return r;
  r.converted = *c;
  r.back = clip;
  r.back.values.clear();
  motion::Status s = motion::from_converted(r.converted, &r.back);
  EXPECT_TRUE(s.ok()) << s.message();
  if (!s.ok()) return r;
  std::vector<motion::Transform> wa;
  std::vector<motion::Transform> wb;
  for (int f = 0; f < clip.frames; ++f) {
    motion::world_transforms(clip.skeleton, clip.frame(f), clip.position_rule, &wa);
    motion::world_transforms(r.back.skeleton, r.back.frame(f), r.back.position_rule, &wb);
    for (std::size_t i = 0; i < wa.size(); ++i) {
      r.rotation = std::max(r.rotation, (wa[i].rotation - wb[i].rotation).cwiseAbs().maxCoeff());
      r.position = std::max(r.position, (wa[i].translation - wb[i].translation).norm());
    }
  }
  const auto& joints = r.converted.layout.joints;
  for (int f = 0; f < r.converted.frames; ++f) {
    for (std::size_t k = 0; k < joints.size(); ++k) {
      if (joints[k].kind != AngleKind::kSwingTwist) continue;
      const double* a = r.converted.at(f, static_cast<int>(k));
      EXPECT_GE(a[0], 0.0);
      EXPECT_LE(a[0], kPi);
      if (f == 0) continue;
      const double* p = r.converted.at(f - 1, static_cast<int>(k));
      r.jump = std::max({r.jump, std::abs(a[1] - p[1]), std::abs(a[2] - p[2])});
    }
  }
  return r;
}

const motion::JointAngleSpec& spec_of(const ConvertedClip& c, int node) {
  for (const auto& s : c.layout.joints) {
    if (s.node == node) return s;
  }
  static motion::JointAngleSpec none;
  ADD_FAILURE() << "node " << node << " is not in the layout";
  return none;
}

int joint_index(const ConvertedClip& c, int node) {
  for (std::size_t k = 0; k < c.layout.joints.size(); ++k) {
    if (c.layout.joints[k].node == node) return static_cast<int>(k);
  }
  return -1;
}

// Uniform random rotation (deterministic seed).
Eigen::Matrix3d random_rotation(std::mt19937_64* rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(*rng), g(*rng), g(*rng), g(*rng));
  return q.normalized().toRotationMatrix();
}

Eigen::Matrix3d euler_matrix(const int axes[3], const Eigen::Vector3d& a) {
  return motion::axis_rotation(axes[0], a[0]) * motion::axis_rotation(axes[1], a[1]) *
         motion::axis_rotation(axes[2], a[2]);
}

double max_diff(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) { return (a - b).cwiseAbs().maxCoeff(); }

// ---- corpus ------------------------------------------------------------------

TEST(ConvertedAnglesCorpus, EveryClipRoundTripsWorldRotationsAndPositions) {
  MOTION_REQUIRE_CORPUS();
  const std::vector<std::string> files = motion_test::corpus_files();
  ASSERT_FALSE(files.empty());
  double worst_rotation = 0.0;
  double worst_position = 0.0;  // relative to skeleton height
  double worst_jump = 0.0;
  std::string worst_rotation_file;
  std::string worst_position_file;
  int swing_twist = 0;
  int euler = 0;
  for (const std::string& path : files) {
    motion::StatusOr<Clip> clip = motion::read_bvh_file(path);
    ASSERT_TRUE(clip.ok()) << clip.status().message();
    const double height = motion::skeleton_height(*clip);
    RoundTrip r = round_trip(*clip);
    const double rel = r.position / height;
    EXPECT_LE(r.rotation, 1e-9) << path;
    EXPECT_LE(rel, 1e-9) << path;
    EXPECT_LE(r.jump, kPi) << path;
    if (r.rotation > worst_rotation) {
      worst_rotation = r.rotation;
      worst_rotation_file = path;
    }
    if (rel > worst_position) {
      worst_position = rel;
      worst_position_file = path;
    }
    worst_jump = std::max(worst_jump, r.jump);
    for (const auto& s : r.converted.layout.joints) (s.kind == AngleKind::kSwingTwist ? swing_twist : euler)++;
  }
  std::cout << "[ corpus   ] " << files.size() << " clips, " << swing_twist << " swing-twist and " << euler
            << " Euler joints\n"
            << "[ corpus   ] worst world rotation error " << worst_rotation << " (" << worst_rotation_file << ")\n"
            << "[ corpus   ] worst position error / height " << worst_position << " (" << worst_position_file << ")\n"
            << "[ corpus   ] largest phi/psi step between frames " << worst_jump << " rad\n";
  RecordProperty("worst_rotation_error", std::to_string(worst_rotation));
  RecordProperty("worst_relative_position_error", std::to_string(worst_position));
}

// The corpus traps: zero-length links and leaf joints fall back to Euler.
TEST(ConvertedAnglesCorpus, ZeroLengthLinksAndLeafJointsFallBackToEuler) {
  MOTION_REQUIRE_CORPUS();
  const std::string dir = motion_test::corpus_dir();
  struct Expect {
    std::string file;
    std::vector<std::string> euler;
    std::vector<std::string> swing;
  };
  const std::vector<Expect> cases = {
      // LHipJoint has OFFSET 0 0 0 but its own link (to LeftUpLeg) is defined;
      // Hips and Spine1, whose children are all at 0 0 0, are the ones that fall back.
      {"/cmu/01_01.bvh",
       {"Hips", "Spine1", "LeftHand", "RightHand"},
       {"LHipJoint", "LeftUpLeg", "LowerBack", "Neck", "LeftArm", "LeftFingerBase", "LThumb"}},
      {"/bandai1/dataset-1_walk_normal_001.bvh",
       {"Head", "Hand_L", "Hand_R", "Toes_L", "Toes_R"},
       {"joint_Root", "Hips", "Chest", "UpperArm_L", "Foot_R"}},
      {"/exporters/sinusoidal.bvh", {"child3"}, {"base", "child1", "child2"}},
  };
  for (const Expect& e : cases) {
    motion::StatusOr<Clip> clip = motion::read_bvh_file(dir + e.file);
    ASSERT_TRUE(clip.ok()) << clip.status().message();
    const motion::AngleLayout layout = motion::choose_angle_layout(*clip);
    auto kind_of = [&](const std::string& name) {
      const int node = clip->skeleton.find(name);
      EXPECT_GE(node, 0) << name;
      for (const auto& s : layout.joints) {
        if (s.node == node) return s.kind;
      }
      return AngleKind::kEuler;
    };
    for (const std::string& n : e.euler) EXPECT_EQ(kind_of(n), AngleKind::kEuler) << e.file << " " << n;
    for (const std::string& n : e.swing) EXPECT_EQ(kind_of(n), AngleKind::kSwingTwist) << e.file << " " << n;
  }
}

// ---- synthetic skeletons -----------------------------------------------------

// root (6 channels) -> a -> b -> End Site, every joint in `axes` order.
Clip chain_clip(const std::array<int, 3>& axes, int frames, std::mt19937_64* rng) {
  Clip clip;
  const int root = add_joint(&clip, "root", -1, Eigen::Vector3d::Zero(), concat(kPos, rotations(axes)));
  const int a = add_joint(&clip, "a", root, Eigen::Vector3d(0.5, 3.0, -0.2), rotations(axes));
  const int b = add_joint(&clip, "b", a, Eigen::Vector3d(2.0, 0.0, 0.0), rotations(axes));
  add_end(&clip, b, Eigen::Vector3d(0.0, 0.0, 1.5));
  finish(&clip, frames);
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  std::uniform_real_distribution<double> pos(-10.0, 10.0);
  for (int f = 0; f < frames; ++f) {
    double* r = channels_of(&clip, f, root);
    for (int i = 0; i < 3; ++i) r[i] = pos(*rng);
    for (int node : {root, a, b}) {
      double* v = channels_of(&clip, f, node) + (node == root ? 3 : 0);
      for (int i = 0; i < 3; ++i) v[i] = angle(*rng);
    }
  }
  return clip;
}

TEST(ConvertedAngles, EveryRotationOrderRoundTrips) {
  std::mt19937_64 rng(1);
  for (const auto& axes : kOrders) {
    Clip clip = chain_clip(axes, 200, &rng);
    RoundTrip r = round_trip(clip);
    for (const auto& s : r.converted.layout.joints) EXPECT_EQ(s.kind, AngleKind::kSwingTwist) << order_name(axes);
    EXPECT_LE(r.rotation, 1e-13) << order_name(axes);
    EXPECT_LE(r.position, 1e-12) << order_name(axes);
    EXPECT_LE(r.jump, kPi) << order_name(axes);
  }
}

// root -> j (link along Y) -> k -> End Site; j swings its link by `degrees`
// about `swing_axis` (X or Z, perpendicular to the link) while twisting.
Clip swing_clip(int swing_axis, double degrees, int frames) {
  Clip clip;
  const std::array<int, 3> zxy = {2, 0, 1};
  const int root = add_joint(&clip, "root", -1, Eigen::Vector3d::Zero(), concat(kPos, rotations(zxy)));
  const int j = add_joint(&clip, "j", root, Eigen::Vector3d(0.0, 2.0, 0.0), rotations(zxy));
  const int k = add_joint(&clip, "k", j, Eigen::Vector3d(0.0, 4.0, 0.0), rotations(zxy));
  add_end(&clip, k, Eigen::Vector3d(1.0, 1.0, 0.0));
  finish(&clip, frames);
  for (int f = 0; f < frames; ++f) {
    double* v = channels_of(&clip, f, j);
    v[swing_axis == 2 ? 0 : 1] = degrees;  // slot 0 = Z, slot 1 = X
    v[2] = 7.0 * f;                        // twist about the rest link (Y)
    channels_of(&clip, f, root)[3] = 3.0 * f;
    double* kv = channels_of(&clip, f, k);
    kv[0] = 20.0;
    kv[1] = -10.0 * f;
  }
  return clip;
}

TEST(ConvertedAngles, SwingOfExactly180DegreesRoundTrips) {
  for (int axis : {0, 2}) {
    RoundTrip r = round_trip(swing_clip(axis, 180.0, 60));
    EXPECT_LE(r.rotation, 1e-13) << axis;
    EXPECT_LE(r.position, 1e-12) << axis;
    EXPECT_LE(r.jump, kPi);
  }
}

TEST(ConvertedAngles, SwingOf179Point9999999DegreesRoundTrips) {
  for (int axis : {0, 2}) {
    for (double deg : {179.9999999, -179.9999999, 179.99999999999}) {
      RoundTrip r = round_trip(swing_clip(axis, deg, 60));
      EXPECT_LE(r.rotation, 1e-13) << axis << " " << deg;
      EXPECT_LE(r.position, 1e-12) << axis << " " << deg;
    }
  }
}

TEST(ConvertedAngles, LinkExactlyAlongThePoleRoundTrips) {
  // u0 = Z; most frames point the link at X or Y, so the pole is Z, and some
  // frames keep the link exactly on it (theta == 0) while twisting.
  Clip clip;
  const std::array<int, 3> zxy = {2, 0, 1};
  const int root = add_joint(&clip, "root", -1, Eigen::Vector3d::Zero(), rotations(zxy));
  const int j = add_joint(&clip, "j", root, Eigen::Vector3d(0.0, 0.0, 3.0), rotations(zxy));
  add_end(&clip, j, Eigen::Vector3d(1.0, 0.0, 2.0));
  const int frames = 40;
  finish(&clip, frames);
  for (int f = 0; f < frames; ++f) {
    double* v = channels_of(&clip, f, root);
    const int phase = f % 8;
    if (phase == 0) {
      v[0] = 15.0 * f;  // Z twist only: the link stays exactly on +Z
    } else if (phase == 4) {
      v[1] = 1e-9 * f;  // a hair off the pole
      v[0] = -40.0;
    } else if (phase < 4) {
      v[2] = 90.0;  // Y rotation: link to +X
    } else {
      v[1] = -90.0;  // X rotation: link to +Y
    }
  }
  RoundTrip r = round_trip(clip);
  const motion::JointAngleSpec& s = spec_of(r.converted, root);
  EXPECT_EQ(s.kind, AngleKind::kSwingTwist);
  EXPECT_EQ(s.pole_axis, 2);
  EXPECT_EQ(r.converted.at(0, joint_index(r.converted, root))[0], 0.0);
  EXPECT_LE(r.rotation, 1e-13);
  EXPECT_LE(r.position, 1e-12);
  EXPECT_LE(r.jump, kPi);
}

TEST(ConvertedAngles, ZeroLengthLinkJointsFallBackToEulerValues) {
  // root -> hip (OFFSET 0 0 0) -> leg -> hand (children all at 0 0 0) -> finger.
  Clip clip;
  const std::array<int, 3> zyx = {2, 1, 0};
  const int root = add_joint(&clip, "root", -1, Eigen::Vector3d::Zero(), concat(kPos, rotations(zyx)));
  const int hip = add_joint(&clip, "hip", root, Eigen::Vector3d::Zero(), rotations(zyx));
  const int leg = add_joint(&clip, "leg", hip, Eigen::Vector3d(0.0, -4.0, 0.0), rotations(zyx));
  const int hand = add_joint(&clip, "hand", leg, Eigen::Vector3d(0.0, -4.0, 1.0), rotations(zyx));
  const int finger = add_joint(&clip, "finger", hand, Eigen::Vector3d::Zero(), rotations(zyx));
  add_end(&clip, finger, Eigen::Vector3d(0.5, 0.0, 0.0));
  add_end(&clip, hand, Eigen::Vector3d::Zero());
  finish(&clip, 30);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-170.0, 170.0);
  for (int f = 0; f < clip.frames; ++f) {
    for (int n : {root, hip, leg, hand, finger}) {
      for (int i = 0; i < 3; ++i) channels_of(&clip, f, n)[i + (n == root ? 3 : 0)] = angle(rng);
    }
  }
  RoundTrip r = round_trip(clip);
  EXPECT_EQ(spec_of(r.converted, root).kind, AngleKind::kEuler);      // its only child is at 0 0 0
  EXPECT_EQ(spec_of(r.converted, hand).kind, AngleKind::kEuler);      // its children are all at 0 0 0
  EXPECT_EQ(spec_of(r.converted, hip).kind, AngleKind::kSwingTwist);  // zero OFFSET, but its own link is defined
  EXPECT_EQ(spec_of(r.converted, leg).kind, AngleKind::kSwingTwist);
  EXPECT_EQ(spec_of(r.converted, finger).kind, AngleKind::kSwingTwist);
  for (int f = 0; f < clip.frames; ++f) {
    for (int n : {root, hand}) {
      const double* c = r.converted.at(f, joint_index(r.converted, n));
      const int first = n == root ? 3 : 0;
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(c[i], channels_of(&clip, f, n)[first + i]);  // copied as-is
        EXPECT_EQ(channels_of(&r.back, f, n)[first + i], channels_of(&clip, f, n)[first + i]);
      }
    }
  }
  EXPECT_LE(r.rotation, 1e-13);
  EXPECT_LE(r.position, 1e-12);
}

TEST(ConvertedAngles, BranchingJointTwistMovesOtherChildrenAndTheyRoundTrip) {
  // chest with neck, left and right shoulder: three non-collinear links.
  Clip clip;
  const std::array<int, 3> zxy = {2, 0, 1};
  const int root = add_joint(&clip, "root", -1, Eigen::Vector3d::Zero(), concat(kPos, rotations(zxy)));
  const int chest = add_joint(&clip, "chest", root, Eigen::Vector3d(0.0, 10.0, 0.0), rotations(zxy));
  const int neck = add_joint(&clip, "neck", chest, Eigen::Vector3d(0.0, 8.0, 1.0), rotations(zxy));
  add_end(&clip, neck, Eigen::Vector3d(0.0, 3.0, 0.0));
  const int ls = add_joint(&clip, "lshoulder", chest, Eigen::Vector3d(4.0, 6.0, -1.0), rotations(zxy));
  add_end(&clip, ls, Eigen::Vector3d(5.0, 0.0, 0.0));
  const int rs = add_joint(&clip, "rshoulder", chest, Eigen::Vector3d(-4.0, 6.0, 0.5), rotations(zxy));
  add_end(&clip, rs, Eigen::Vector3d(-5.0, 0.0, 0.0));
  finish(&clip, 120);
  for (int f = 0; f < clip.frames; ++f) {
    double* c = channels_of(&clip, f, chest);
    c[0] = 30.0 * std::sin(0.1 * f);
    c[1] = 20.0 * std::cos(0.07 * f);
    c[2] = 3.0 * f;  // twist about Y, which the neck link is not along
    channels_of(&clip, f, root)[5] = 2.0 * f;
    channels_of(&clip, f, ls)[1] = 10.0 * f;
  }
  RoundTrip r = round_trip(clip);
  const motion::JointAngleSpec& s = spec_of(r.converted, chest);
  ASSERT_EQ(s.kind, AngleKind::kSwingTwist);
  EXPECT_EQ(s.primary_child, neck);
  // psi is what places the shoulders: changing it alone moves them.
  ConvertedClip moved = r.converted;
  moved.at(5, joint_index(moved, chest))[2] += 0.3;
  Clip back = clip;
  ASSERT_TRUE(motion::from_converted(moved, &back).ok());
  const auto p0 = motion::world_positions(r.back, 5);
  const auto p1 = motion::world_positions(back, 5);
  EXPECT_LE((p0[static_cast<std::size_t>(neck)] - p1[static_cast<std::size_t>(neck)]).norm(), 1e-12);
  EXPECT_GT((p0[static_cast<std::size_t>(ls)] - p1[static_cast<std::size_t>(ls)]).norm(), 1.0);
  EXPECT_GT((p0[static_cast<std::size_t>(rs)] - p1[static_cast<std::size_t>(rs)]).norm(), 1.0);
  // And the round trip returns every node (shoulders and their End Sites included).
  EXPECT_LE(r.rotation, 1e-13);
  EXPECT_LE(r.position, 1e-12);
}

TEST(ConvertedAngles, OneAndTwoRotationChannelJointsFallBackToEuler) {
  Clip clip;
  const int root = add_joint(&clip, "root", -1, Eigen::Vector3d::Zero(), concat(kPos, {Channel::kYrotation}));
  const int two =
      add_joint(&clip, "two", root, Eigen::Vector3d(0.0, 2.0, 0.0), {Channel::kXrotation, Channel::kZrotation});
  const int three = add_joint(&clip, "three", two, Eigen::Vector3d(0.0, 2.0, 0.0), rotations({1, 0, 2}));
  const int none = add_joint(&clip, "none", three, Eigen::Vector3d(1.0, 0.0, 0.0), kPos);
  add_end(&clip, none, Eigen::Vector3d(1.0, 0.0, 0.0));
  finish(&clip, 20);
  for (int f = 0; f < clip.frames; ++f) {
    channels_of(&clip, f, root)[3] = 11.0 * f;
    channels_of(&clip, f, two)[0] = -5.0 * f;
    channels_of(&clip, f, two)[1] = 3.5 * f;
    channels_of(&clip, f, three)[2] = 8.0 * f;
    channels_of(&clip, f, none)[0] = 1.0 + 0.1 * f;
  }
  RoundTrip r = round_trip(clip);
  EXPECT_EQ(spec_of(r.converted, root).kind, AngleKind::kEuler);
  EXPECT_EQ(spec_of(r.converted, root).rotation_channels, 1);
  EXPECT_EQ(spec_of(r.converted, two).kind, AngleKind::kEuler);
  EXPECT_EQ(spec_of(r.converted, none).kind, AngleKind::kEuler);
  EXPECT_EQ(spec_of(r.converted, three).kind, AngleKind::kSwingTwist);
  const double* c = r.converted.at(7, joint_index(r.converted, two));
  EXPECT_EQ(c[0], -35.0);
  EXPECT_EQ(c[1], 3.5 * 7);
  EXPECT_EQ(c[2], 0.0);
  EXPECT_EQ(r.converted.at(7, joint_index(r.converted, root))[1], 0.0);
  EXPECT_EQ(r.back.values[0], clip.values[0]);
  EXPECT_LE(r.rotation, 1e-13);
  EXPECT_LE(r.position, 1e-12);
}

TEST(ConvertedAngles, SpinningJointsAreUnwrapped) {
  // A root that turns 25 degrees a frame about the world Y axis and a child
  // twisting 30 degrees a frame: phi and psi climb past 2 pi without jumps.
  Clip clip;
  const std::array<int, 3> yxz = {1, 0, 2};
  const int root = add_joint(&clip, "root", -1, Eigen::Vector3d::Zero(), rotations(yxz));
  const int arm = add_joint(&clip, "arm", root, Eigen::Vector3d(3.0, 0.0, 0.0), rotations(yxz));
  add_end(&clip, arm, Eigen::Vector3d(2.0, 0.0, 0.0));
  finish(&clip, 100);
  for (int f = 0; f < clip.frames; ++f) {
    channels_of(&clip, f, root)[0] = 25.0 * f;
    channels_of(&clip, f, root)[1] = 10.0;
    channels_of(&clip, f, arm)[1] = 30.0 * f;  // X: a twist about the arm's own link
  }
  RoundTrip r = round_trip(clip);
  EXPECT_LE(r.jump, kPi);
  const int k = joint_index(r.converted, root);
  ASSERT_EQ(r.converted.layout.joints[static_cast<std::size_t>(k)].kind, AngleKind::kSwingTwist);
  EXPECT_EQ(r.converted.layout.joints[static_cast<std::size_t>(k)].pole_axis, 1);
  const double phi_span = std::abs(r.converted.at(99, k)[1] - r.converted.at(0, k)[1]);
  EXPECT_NEAR(phi_span, 99 * 25.0 * kPi / 180.0, 1e-9);
  const int a = joint_index(r.converted, arm);
  EXPECT_NEAR(std::abs(r.converted.at(99, a)[2] - r.converted.at(0, a)[2]), 99 * 30.0 * kPi / 180.0, 1e-9);
  EXPECT_LE(r.rotation, 1e-13);
}

TEST(ConvertedAngles, LayoutThatDoesNotFitIsRejected) {
  std::mt19937_64 rng(5);
  Clip a = chain_clip({2, 0, 1}, 5, &rng);
  Clip b;
  add_joint(&b, "root", -1, Eigen::Vector3d::Zero(), rotations({2, 0, 1}));
  add_end(&b, 0, Eigen::Vector3d(1.0, 0.0, 0.0));
  finish(&b, 5);
  motion::StatusOr<ConvertedClip> bad = motion::to_converted(a, motion::choose_angle_layout(b));
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), motion::ErrorCode::kInvalidArgument);

  motion::AngleLayout layout = motion::choose_angle_layout(a);
  layout.joints[1].pole_axis = 3;
  EXPECT_EQ(motion::to_converted(a, layout).status().code(), motion::ErrorCode::kInvalidArgument);

  motion::StatusOr<ConvertedClip> good = motion::to_converted(a, motion::choose_angle_layout(a));
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(motion::from_converted(*good, &b).code(), motion::ErrorCode::kInvalidArgument);
  Clip shorter = a;
  shorter.frames = 4;
  EXPECT_EQ(motion::from_converted(*good, &shorter).code(), motion::ErrorCode::kInvalidArgument);
}

// ---- euler_from_matrix -------------------------------------------------------

TEST(EulerFromMatrix, GimbalLockMiddleAngleExactly90) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  for (const auto& axes : kOrders) {
    for (double mid : {90.0, -90.0}) {
      for (int t = 0; t < 50; ++t) {
        const Eigen::Vector3d e(angle(rng), mid, angle(rng));
        const Eigen::Matrix3d m = euler_matrix(axes.data(), e);
        const Eigen::Vector3d got = motion::euler_from_matrix(m, axes.data());
        EXPECT_LE(max_diff(euler_matrix(axes.data(), got), m), 1e-12) << order_name(axes);
        EXPECT_NEAR(got[1], mid, 1e-6) << order_name(axes);
        // With `near`, the free first angle follows it.
        const double near[3] = {e[0], mid, e[2]};
        const Eigen::Vector3d n = motion::euler_from_matrix(m, axes.data(), near);
        EXPECT_LE(max_diff(euler_matrix(axes.data(), n), m), 1e-12) << order_name(axes);
        EXPECT_NEAR(n[0], e[0], 1e-9);
        EXPECT_NEAR(n[2], e[2], 1e-6);
      }
    }
  }
}

TEST(EulerFromMatrix, RandomRotationsRebuildForAllOrders) {
  std::mt19937_64 rng(11);
  for (const auto& axes : kOrders) {
    for (int t = 0; t < 2000; ++t) {
      const Eigen::Matrix3d m = random_rotation(&rng);
      const Eigen::Vector3d e = motion::euler_from_matrix(m, axes.data());
      EXPECT_LE(max_diff(euler_matrix(axes.data(), e), m), 1e-12) << order_name(axes);
      EXPECT_LE(std::abs(e[1]), 90.0);
      for (int i : {0, 2}) EXPECT_LE(std::abs(e[i]), 180.0 + 1e-12);
    }
  }
}

TEST(EulerFromMatrix, NearPicksTheSolutionWithin180DegreesOfNear) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> far(-720.0, 720.0);
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  std::uniform_real_distribution<double> jitter(-5.0, 5.0);
  for (const auto& axes : kOrders) {
    for (int t = 0; t < 2000; ++t) {
      // Any near: the rotation is kept and every angle is within 180 of near.
      const Eigen::Matrix3d m = random_rotation(&rng);
      const double near[3] = {far(rng), far(rng), far(rng)};
      const Eigen::Vector3d e = motion::euler_from_matrix(m, axes.data(), near);
      EXPECT_LE(max_diff(euler_matrix(axes.data(), e), m), 1e-12) << order_name(axes);
      for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(e[i] - near[i]), 180.0 + 1e-9) << order_name(axes);
      // Near a known solution (either family, any 360 multiple): that one comes back.
      Eigen::Vector3d truth(angle(rng), angle(rng) / 2.2, angle(rng));
      if (t % 2 == 1) truth = Eigen::Vector3d(truth[0] + 180.0, 180.0 - truth[1], truth[2] - 180.0);
      truth += 360.0 * Eigen::Vector3d(static_cast<double>(t % 3 - 1), static_cast<double>(t % 5 - 2), 0.0);
      const double close[3] = {truth[0] + jitter(rng), truth[1] + jitter(rng), truth[2] + jitter(rng)};
      const Eigen::Vector3d got = motion::euler_from_matrix(euler_matrix(axes.data(), truth), axes.data(), close);
      EXPECT_LE((got - truth).cwiseAbs().maxCoeff(), 1e-9) << order_name(axes);
    }
  }
}

}  // namespace
