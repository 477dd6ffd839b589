// Forward kinematics and skeleton helpers (docs/method.md#motion-model).
//
// Hand-computed positions on small skeletons for every rotation order, the
// position-channel rules, several roots, an order-change invariance property,
// and the whole corpus against an independent forward kinematics written here
// with plain double arrays.
#include "motion/kinematics.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "motion/bvh.h"
#include "motion/skeleton.h"
#include "motion/status.h"
#include "test_support.h"

namespace {

using motion::Channel;
using motion::Clip;
using motion::PositionRule;
using motion::Skeleton;

constexpr double kTight = 1e-12;

using motion_test::add_end_site;
using motion_test::add_joint;

using motion_test::make_clip;

// Rotation channels for "XYZ", "ZXY", ...
std::vector<Channel> rotation_channels(const std::string& order) {
  std::vector<Channel> c;
  for (char ch : order) {
    c.push_back(ch == 'X' ? Channel::kXrotation : ch == 'Y' ? Channel::kYrotation : Channel::kZrotation);
  }
  return c;
}

const std::vector<Channel> kXYZpos = {Channel::kXposition, Channel::kYposition, Channel::kZposition};

std::vector<Channel> concat(std::vector<Channel> a, const std::vector<Channel>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

void expect_position(const Eigen::Vector3d& got, double x, double y, double z, double tol, const std::string& what) {
  EXPECT_NEAR(got.x(), x, tol) << what << " x";
  EXPECT_NEAR(got.y(), y, tol) << what << " y";
  EXPECT_NEAR(got.z(), z, tol) << what << " z";
}

// ---------------------------------------------------------------------------
// Independent rotation arithmetic on plain arrays (row-major), for the
// property test and the corpus comparison. Nothing here calls the library.

using M3 = std::array<double, 9>;
using M4 = std::array<double, 16>;

double deg_to_rad(double d) { return d / 180.0 * std::numbers::pi; }

M3 m3_axis(int axis, double degrees) {
  const double c = std::cos(deg_to_rad(degrees));
  const double s = std::sin(deg_to_rad(degrees));
  if (axis == 0) return {1, 0, 0, 0, c, -s, 0, s, c};
  if (axis == 1) return {c, 0, s, 0, 1, 0, -s, 0, c};
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}

// Product of two row-major N x N matrices.
template <std::size_t N>
std::array<double, N * N> mat_mul(const std::array<double, N * N>& a, const std::array<double, N * N>& b) {
  std::array<double, N * N> r{};
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = 0; j < N; ++j) {
      double s = 0.0;
      for (std::size_t k = 0; k < N; ++k) s += a[i * N + k] * b[k * N + j];
      r[i * N + j] = s;
    }
  }
  return r;
}

M3 m3_mul(const M3& a, const M3& b) { return mat_mul<3>(a, b); }

using Order = std::array<int, 3>;  // axes in the listed order, 0/1/2 = X/Y/Z

const std::array<const char*, 6> kOrderNames = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

Order order_of(const std::string& name) {
  Order o{};
  for (std::size_t i = 0; i < 3; ++i) o[i] = name[i] - 'X';
  return o;
}

// R = R_{o0}(a0) * R_{o1}(a1) * R_{o2}(a2).
M3 m3_euler(const Order& o, const std::array<double, 3>& a) {
  M3 r = m3_axis(o[0], a[0]);
  r = m3_mul(r, m3_axis(o[1], a[1]));
  return m3_mul(r, m3_axis(o[2], a[2]));
}

// Angles (degrees, listed order) with m3_euler(o, angles) == r, for a
// Tait-Bryan order (i, j, k): sin(a1) = eps * r(i,k), eps = +1 for the cyclic
// orders XYZ, YZX, ZXY and -1 for the others.
std::array<double, 3> m3_extract(const Order& o, const M3& r) {
  const std::size_t i = static_cast<std::size_t>(o[0]);
  const std::size_t j = static_cast<std::size_t>(o[1]);
  const std::size_t k = static_cast<std::size_t>(o[2]);
  const double eps = (o[1] == (o[0] + 1) % 3) ? 1.0 : -1.0;
  auto at = [&](std::size_t row, std::size_t col) { return r[row * 3 + col]; };
  const double sb = std::fmax(-1.0, std::fmin(1.0, eps * at(i, k)));
  const double to_deg = 180.0 / std::numbers::pi;
  return {std::atan2(-eps * at(j, k), at(k, k)) * to_deg, std::asin(sb) * to_deg,
          std::atan2(-eps * at(i, j), at(i, i)) * to_deg};
}

double m3_max_diff(const M3& a, const M3& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < 9; ++i) d = std::fmax(d, std::fabs(a[i] - b[i]));
  return d;
}

M4 m4_identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

M4 m4_mul(const M4& a, const M4& b) { return mat_mul<4>(a, b); }

M4 m4_translation(double x, double y, double z) {
  M4 m = m4_identity();
  m[3] = x;
  m[7] = y;
  m[11] = z;
  return m;
}

M4 m4_rotation(int axis, double degrees) {
  const M3 r = m3_axis(axis, degrees);
  M4 m = m4_identity();
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) m[i * 4 + j] = r[i * 3 + j];
  }
  return m;
}

// World 4x4 matrices of every node for frame `f`: local = T(t) * R, t the
// OFFSET with the position channels replacing or added to it, R the product of
// the rotation channels in file order.
std::vector<M4> reference_world(const Clip& clip, int f) {
  const Skeleton& sk = clip.skeleton;
  const double* row = clip.frame(f);
  std::vector<M4> world(sk.nodes.size());
  int column = 0;  // channel columns counted here, not taken from first_channel
  for (std::size_t n = 0; n < sk.nodes.size(); ++n) {
    const motion::Node& node = sk.nodes[n];
    std::array<double, 3> t = {node.offset.x(), node.offset.y(), node.offset.z()};
    M4 rot = m4_identity();
    for (Channel c : node.channels) {
      const double v = row[column++];
      switch (c) {
        case Channel::kXposition:
        case Channel::kYposition:
        case Channel::kZposition: {
          const std::size_t axis = c == Channel::kXposition ? 0 : c == Channel::kYposition ? 1 : 2;
          t[axis] = clip.position_rule == PositionRule::kReplace ? v : t[axis] + v;
          break;
        }
        case Channel::kXrotation: rot = m4_mul(rot, m4_rotation(0, v)); break;
        case Channel::kYrotation: rot = m4_mul(rot, m4_rotation(1, v)); break;
        case Channel::kZrotation: rot = m4_mul(rot, m4_rotation(2, v)); break;
      }
    }
    const M4 local = m4_mul(m4_translation(t[0], t[1], t[2]), rot);
    if (node.parent < 0) {
      world[n] = local;
    } else {
      EXPECT_LT(static_cast<std::size_t>(node.parent), n) << "parent after child";
      world[n] = m4_mul(world[static_cast<std::size_t>(node.parent)], local);
    }
  }
  EXPECT_EQ(column, clip.channel_count());
  return world;
}

// ---------------------------------------------------------------------------
// Every rotation order, hand-computed.
//
// ROOT at OFFSET (10, 0, 0), no position channels, three rotation channels in
// the order under test with X = 90, Y = 30, Z = 45 degrees (whatever column
// they sit in); an End Site at OFFSET v = (1, 2, 3). Its position is
// (10, 0, 0) + R v, R the product in listed order, applied right to left:
//   Rx(90): (x, y, z) -> (x, -z, y)
//   Ry(30): (x, y, z) -> (c x + z/2, y, -x/2 + c z),     c = sqrt(3)/2
//   Rz(45): (x, y, z) -> (h (x - y), h (x + y), z),      h = sqrt(2)/2
struct OrderCase {
  const char* order;
  double x, y, z;  // expected End Site position
};

// XYZ: Rz v = (-h, 3h, 3); Ry -> (3/2 - ch, 3h, h/2 + 3c); Rx -> (3/2 - ch, -(h/2 + 3c), 3h)
// XZY: Ry v = (c + 3/2, 2, 3c - 1/2); Rz -> (h(c - 1/2), h(c + 7/2), 3c - 1/2);
//      Rx -> (h(c - 1/2), 1/2 - 3c, h(c + 7/2))
// YXZ: Rz v = (-h, 3h, 3); Rx -> (-h, -3, 3h); Ry -> (h(3/2 - c), -3, h(1/2 + 3c))
// YZX: Rx v = (1, -3, 2); Rz -> (4h, -2h, 2); Ry -> (4ch + 1, -2h, 2c - 2h)
//      = (1 + sqrt 6, -sqrt 2, sqrt 3 - sqrt 2)
// ZXY: Ry v = (c + 3/2, 2, 3c - 1/2); Rx -> (c + 3/2, 1/2 - 3c, 2); Rz -> (h(1 + 4c), h(2 - 2c), 2)
// ZYX: Rx v = (1, -3, 2); Ry -> (c + 1, -3, 2c - 1/2); Rz -> (h(c + 4), h(c - 2), 2c - 1/2)
// plus 10 on x.
const OrderCase kOrderCases[] = {
    {"XYZ", 10.887627564304205, -2.951629601946590, 2.121320343559643},
    {"XZY", 10.258819045102520, -2.098076211353316, 3.087246169848711},
    {"YXZ", 10.448287736084026, -3.000000000000000, 2.190670697680658},
    {"YZX", 13.449489742783179, -1.414213562373095, 0.317837245195782},
    {"ZXY", 13.156596523969725, 0.189468690981506, 2.000000000000000},
    {"ZYX", 13.440799560441985, -0.801841126677301, 1.232050807568877},
};

TEST(Kinematics, EveryRotationOrderMatchesHandComputedEndSite) {
  for (const OrderCase& oc : kOrderCases) {
    SCOPED_TRACE(oc.order);
    Skeleton sk;
    std::vector<Channel> ch = rotation_channels(oc.order);
    int root = add_joint(&sk, "root", -1, 10, 0, 0, ch);
    int end = add_end_site(&sk, root, 1, 2, 3);
    std::vector<double> row;
    for (Channel c : ch) row.push_back(c == Channel::kXrotation ? 90.0 : c == Channel::kYrotation ? 30.0 : 45.0);
    Clip clip = make_clip(sk, {row});
    std::vector<Eigen::Vector3d> p = motion::world_positions(clip, 0);
    ASSERT_EQ(p.size(), 2u);
    expect_position(p[static_cast<std::size_t>(root)], 10, 0, 0, kTight, "root");
    expect_position(p[static_cast<std::size_t>(end)], oc.x, oc.y, oc.z, kTight, "end site");
  }
}

TEST(Kinematics, LocalRotationIsProductInListedOrder) {
  // Rz(90) * Rx(90) maps X to Y and Y to Z; Rx(90) * Rz(90) maps X to Z and Y to -X.
  Skeleton sk;
  add_joint(&sk, "a", -1, 0, 0, 0, rotation_channels("ZX"));
  add_joint(&sk, "b", -1, 0, 0, 0, rotation_channels("XZ"));
  sk.finalize();
  const double row[] = {90, 90, 90, 90};
  Eigen::Matrix3d ra = motion::local_rotation(sk.nodes[0], row);
  Eigen::Matrix3d rb = motion::local_rotation(sk.nodes[1], row);
  EXPECT_LT((ra * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), kTight);
  EXPECT_LT((ra * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), kTight);
  EXPECT_LT((rb * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitZ()).norm(), kTight);
  EXPECT_LT((rb * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitX()).norm(), kTight);
}

// ---------------------------------------------------------------------------
// A 3-level chain with a root carrying position channels, and End Sites.

TEST(Kinematics, ThreeLevelChainAndEndSitesMatchHandComputed) {
  // root: OFFSET 0, Xposition Yposition Zposition Zrotation = (1, 2, 3, 90)
  //   -> at (1, 2, 3), world rotation Rz(90): (x, y, z) -> (-y, x, z)
  // j1: OFFSET (2, 0, 0), Zrotation 90
  //   -> (1, 2, 3) + Rz90 (2, 0, 0) = (1, 2, 3) + (0, 2, 0) = (1, 4, 3); world Rz(180)
  // j2: OFFSET (0, 3, 0), Xrotation 90
  //   -> (1, 4, 3) + Rz180 (0, 3, 0) = (1, 4, 3) + (0, -3, 0) = (1, 1, 3); world Rz180 * Rx90
  // j2's End Site: OFFSET (0, 0, 4)
  //   -> Rx90 (0, 0, 4) = (0, -4, 0), Rz180 -> (0, 4, 0): (1, 5, 3)
  // j1's second child, an End Site at OFFSET 0 0 0 (Bandai style): at j1, (1, 4, 3).
  Skeleton sk;
  int root = add_joint(&sk, "root", -1, 0, 0, 0, concat(kXYZpos, {Channel::kZrotation}));
  int j1 = add_joint(&sk, "j1", root, 2, 0, 0, {Channel::kZrotation});
  int j2 = add_joint(&sk, "j2", j1, 0, 3, 0, {Channel::kXrotation});
  int e2 = add_end_site(&sk, j2, 0, 0, 4);
  int e1 = add_end_site(&sk, j1, 0, 0, 0);
  Clip clip = make_clip(sk, {{0, 0, 0, 0, 0, 0}, {1, 2, 3, 90, 90, 90}});
  std::vector<Eigen::Vector3d> p = motion::world_positions(clip, 1);
  expect_position(p[static_cast<std::size_t>(root)], 1, 2, 3, kTight, "root");
  expect_position(p[static_cast<std::size_t>(j1)], 1, 4, 3, kTight, "j1");
  expect_position(p[static_cast<std::size_t>(j2)], 1, 1, 3, kTight, "j2");
  expect_position(p[static_cast<std::size_t>(e2)], 1, 5, 3, kTight, "j2 end site");
  expect_position(p[static_cast<std::size_t>(e1)], 1, 4, 3, kTight, "zero-offset end site");
  // Frame 0 is the rest pose: offsets summed.
  std::vector<Eigen::Vector3d> rest = motion::world_positions(clip, 0);
  expect_position(rest[static_cast<std::size_t>(j2)], 2, 3, 0, kTight, "rest j2");
  expect_position(rest[static_cast<std::size_t>(e2)], 2, 3, 4, kTight, "rest j2 end site");
}

TEST(Kinematics, RootPositionChannelsUnderBothRules) {
  // Zero root OFFSET: both rules put the root at its channels (1, 2, 3).
  // OFFSET (5, 5, 5): kAdd gives (6, 7, 8), kReplace gives (1, 2, 3).
  for (double off : {0.0, 5.0}) {
    Skeleton sk;
    int root = add_joint(&sk, "root", -1, off, off, off, kXYZpos);
    int end = add_end_site(&sk, root, 0, 1, 0);
    Clip add = make_clip(sk, {{1, 2, 3}}, PositionRule::kAdd);
    Clip rep = make_clip(sk, {{1, 2, 3}}, PositionRule::kReplace);
    std::vector<Eigen::Vector3d> pa = motion::world_positions(add, 0);
    std::vector<Eigen::Vector3d> pr = motion::world_positions(rep, 0);
    expect_position(pa[static_cast<std::size_t>(root)], 1 + off, 2 + off, 3 + off, kTight, "add root");
    expect_position(pa[static_cast<std::size_t>(end)], 1 + off, 3 + off, 3 + off, kTight, "add end");
    expect_position(pr[static_cast<std::size_t>(root)], 1, 2, 3, kTight, "replace root");
    expect_position(pr[static_cast<std::size_t>(end)], 1, 3, 3, kTight, "replace end");
  }
}

TEST(Kinematics, NonRootPositionChannelsReplaceVersusAdd) {
  // root: OFFSET 0, Zrotation 90: world Rz90, (x, y, z) -> (-y, x, z)
  // j: OFFSET (1, 2, 3), Xposition Yposition Zposition Xrotation = (10, 20, 30, 90)
  //   replace: local t = (10, 20, 30)            -> Rz90 t = (-20, 10, 30)
  //   add:     local t = (1+10, 2+20, 3+30)       -> Rz90 t = (-22, 11, 33)
  // j's End Site OFFSET (0, 1, 0): world Rz90 * Rx90; Rx90 (0, 1, 0) = (0, 0, 1),
  //   Rz90 -> (0, 0, 1): j + (0, 0, 1)
  Skeleton sk;
  int root = add_joint(&sk, "root", -1, 0, 0, 0, {Channel::kZrotation});
  int j = add_joint(&sk, "j", root, 1, 2, 3, concat(kXYZpos, {Channel::kXrotation}));
  int e = add_end_site(&sk, j, 0, 1, 0);
  const std::vector<std::vector<double>> rows = {{90, 10, 20, 30, 90}};
  std::vector<Eigen::Vector3d> pr = motion::world_positions(make_clip(sk, rows, PositionRule::kReplace), 0);
  std::vector<Eigen::Vector3d> pa = motion::world_positions(make_clip(sk, rows, PositionRule::kAdd), 0);
  expect_position(pr[static_cast<std::size_t>(j)], -20, 10, 30, kTight, "replace j");
  expect_position(pr[static_cast<std::size_t>(e)], -20, 10, 31, kTight, "replace end");
  expect_position(pa[static_cast<std::size_t>(j)], -22, 11, 33, kTight, "add j");
  expect_position(pa[static_cast<std::size_t>(e)], -22, 11, 34, kTight, "add end");
}

TEST(Kinematics, PartialPositionChannelsTouchOnlyTheirAxis) {
  // Root OFFSET (5, 6, 7), channels Yposition Zrotation = (4, 0):
  //   replace -> (5, 4, 7); add -> (5, 10, 7)
  // Child j OFFSET (1, 2, 3), channel Yposition = 7 only:
  //   replace -> local (1, 7, 3); add -> local (1, 9, 3)
  Skeleton sk;
  int root = add_joint(&sk, "root", -1, 5, 6, 7, {Channel::kYposition, Channel::kZrotation});
  int j = add_joint(&sk, "j", root, 1, 2, 3, {Channel::kYposition});
  const std::vector<std::vector<double>> rows = {{4, 0, 7}};
  std::vector<Eigen::Vector3d> pr = motion::world_positions(make_clip(sk, rows, PositionRule::kReplace), 0);
  std::vector<Eigen::Vector3d> pa = motion::world_positions(make_clip(sk, rows, PositionRule::kAdd), 0);
  expect_position(pr[static_cast<std::size_t>(root)], 5, 4, 7, kTight, "replace root");
  expect_position(pr[static_cast<std::size_t>(j)], 6, 11, 10, kTight, "replace j");
  expect_position(pa[static_cast<std::size_t>(root)], 5, 10, 7, kTight, "add root");
  expect_position(pa[static_cast<std::size_t>(j)], 6, 19, 10, kTight, "add j");
  // local_translation directly.
  Skeleton s2 = sk;
  s2.finalize();
  const double row[] = {4, 0, 7};
  Eigen::Vector3d tr = motion::local_translation(s2.nodes[1], row, PositionRule::kReplace);
  Eigen::Vector3d ta = motion::local_translation(s2.nodes[1], row, PositionRule::kAdd);
  expect_position(tr, 1, 7, 3, kTight, "local replace");
  expect_position(ta, 1, 9, 3, kTight, "local add");
}

TEST(Kinematics, SeveralRootsAreIndependentHierarchies) {
  // Root A: Xposition Yposition Zposition Yrotation = (1, 0, 0, 90); Ry90: (x, y, z) -> (z, y, -x)
  //   child a1 OFFSET (2, 0, 0) -> (1, 0, 0) + (0, 0, -2) = (1, 0, -2)
  // Root B: OFFSET (100, 0, 0), Zrotation 90 only (no position channels)
  //   child b1 OFFSET (0, 3, 0) -> (100, 0, 0) + Rz90 (0, 3, 0) = (97, 0, 0)
  //   b1's End Site OFFSET (1, 0, 0), b1 Xrotation 0 -> (97, 1, 0)
  Skeleton sk;
  int a = add_joint(&sk, "A", -1, 0, 0, 0, concat(kXYZpos, {Channel::kYrotation}));
  int a1 = add_joint(&sk, "a1", a, 2, 0, 0, {Channel::kXrotation});
  int b = add_joint(&sk, "B", -1, 100, 0, 0, {Channel::kZrotation});
  int b1 = add_joint(&sk, "b1", b, 0, 3, 0, {Channel::kXrotation});
  int be = add_end_site(&sk, b1, 1, 0, 0);
  Clip clip = make_clip(sk, {{1, 0, 0, 90, 0, 90, 0}});
  EXPECT_EQ(clip.skeleton.roots(), (std::vector<int>{a, b}));
  EXPECT_EQ(clip.skeleton.nodes[static_cast<std::size_t>(b)].first_channel, 5);
  std::vector<Eigen::Vector3d> p = motion::world_positions(clip, 0);
  expect_position(p[static_cast<std::size_t>(a)], 1, 0, 0, kTight, "A");
  expect_position(p[static_cast<std::size_t>(a1)], 1, 0, -2, kTight, "a1");
  expect_position(p[static_cast<std::size_t>(b)], 100, 0, 0, kTight, "B");
  expect_position(p[static_cast<std::size_t>(b1)], 97, 0, 0, kTight, "b1");
  expect_position(p[static_cast<std::size_t>(be)], 97, 1, 0, kTight, "b1 end");
  EXPECT_EQ(clip.skeleton.chain_to(be), (std::vector<int>{b, b1, be}));
}

// ---------------------------------------------------------------------------
// Property: the same rotation written in another channel order gives the same
// world positions.

TEST(Kinematics, PositionsInvariantUnderRotationOrderChange) {
  std::mt19937_64 rng(20080101);
  std::uniform_real_distribution<double> wide(-180.0, 180.0);
  std::uniform_real_distribution<double> middle(-85.0, 85.0);
  std::uniform_real_distribution<double> pos(-50.0, 50.0);
  // Skeleton: root (position + rotation), spine, two branches with End Sites.
  auto build = [](const std::string& order, bool rotations_first) {
    Skeleton sk;
    std::vector<Channel> rot = rotation_channels(order);
    int root = add_joint(&sk, "root", -1, 0, 0, 0, rotations_first ? concat(rot, kXYZpos) : concat(kXYZpos, rot));
    int spine = add_joint(&sk, "spine", root, 0, 10, 0, rot);
    int l = add_joint(&sk, "l", spine, 3, 4, 0, rot);
    int r = add_joint(&sk, "r", spine, -3, 4, 1, rot);
    add_end_site(&sk, l, 0, 5, 0);
    add_end_site(&sk, r, 1, 1, 1);
    return sk;
  };
  const std::size_t kJoints = 4;
  int compared = 0;
  for (int trial = 0; trial < 20; ++trial) {
    for (const char* from : kOrderNames) {
      const Order of = order_of(from);
      std::array<double, 3> root_pos = {pos(rng), pos(rng), pos(rng)};
      std::vector<std::array<double, 3>> angles(kJoints);
      for (auto& a : angles) a = {wide(rng), middle(rng), wide(rng)};
      std::vector<double> row_a(root_pos.begin(), root_pos.end());
      for (const auto& a : angles) row_a.insert(row_a.end(), a.begin(), a.end());
      Clip clip_a = make_clip(build(from, false), {row_a});
      std::vector<Eigen::Vector3d> pa = motion::world_positions(clip_a, 0);
      for (const char* to : kOrderNames) {
        if (std::string(to) == from) continue;
        SCOPED_TRACE(std::string(from) + " -> " + to + " trial " + std::to_string(trial));
        const Order ot = order_of(to);
        std::vector<double> row_b;
        for (std::size_t j = 0; j < kJoints; ++j) {
          const M3 r = m3_euler(of, angles[j]);
          const std::array<double, 3> b = m3_extract(ot, r);
          // The extraction itself must reproduce the rotation.
          ASSERT_LT(m3_max_diff(m3_euler(ot, b), r), 1e-12) << "test Euler extraction, joint " << j;
          row_b.insert(row_b.end(), b.begin(), b.end());
          if (j == 0) row_b.insert(row_b.end(), root_pos.begin(), root_pos.end());
        }
        Clip clip_b = make_clip(build(to, true), {row_b});
        std::vector<Eigen::Vector3d> pb = motion::world_positions(clip_b, 0);
        ASSERT_EQ(pa.size(), pb.size());
        for (std::size_t n = 0; n < pa.size(); ++n) {
          EXPECT_LT((pa[n] - pb[n]).norm(), 1e-9) << "node " << clip_a.skeleton.nodes[n].name;
          ++compared;
        }
        // And the angles of one order, read in another order, must not agree
        // (the skeleton is sensitive to the order at all).
        Clip clip_wrong = make_clip(build(to, false), {row_a});
        std::vector<Eigen::Vector3d> pw = motion::world_positions(clip_wrong, 0);
        double worst = 0.0;
        for (std::size_t n = 0; n < pa.size(); ++n) worst = std::fmax(worst, (pa[n] - pw[n]).norm());
        EXPECT_GT(worst, 1e-3);
      }
    }
  }
  EXPECT_EQ(compared, 20 * 6 * 5 * 6);
}

// ---------------------------------------------------------------------------
// Skeleton helpers.

// 0 Hips (root, 6 ch)            offset (0, 0, 0)
// 1   Spine (3 ch)               (0, 10, 0)
// 2     Head (2 ch: Z X)         (0, 8, 0)
// 3       Head_end               (0, 4, 0)
// 4     LArm (3 ch)              (5, 0, 0)
// 5       LHand (1 ch: Y)        (0, 0, 0)   no End Site, no children
// 6   RLeg (3 ch)                (-2, -9, 0)
// 7     RLeg_end                 (0, -9, 0)
// 8 Prop (second root, 3 ch)     (100, 5, 0)
// 9   Prop_end                   (1, 0, 0)
Skeleton helper_skeleton() {
  Skeleton sk;
  add_joint(&sk, "Hips", -1, 0, 0, 0, concat(kXYZpos, rotation_channels("ZXY")));
  add_joint(&sk, "Spine", 0, 0, 10, 0, rotation_channels("ZXY"));
  add_joint(&sk, "Head", 1, 0, 8, 0, rotation_channels("ZX"));
  add_end_site(&sk, 2, 0, 4, 0);
  add_joint(&sk, "LArm", 1, 5, 0, 0, rotation_channels("ZXY"));
  add_joint(&sk, "LHand", 4, 0, 0, 0, rotation_channels("Y"));
  add_joint(&sk, "RLeg", 0, -2, -9, 0, rotation_channels("ZXY"));
  add_end_site(&sk, 6, 0, -9, 0);
  add_joint(&sk, "Prop", -1, 100, 5, 0, rotation_channels("ZXY"));
  add_end_site(&sk, 8, 1, 0, 0);
  sk.finalize();
  return sk;
}

TEST(Skeleton, CountsAndChannelLayout) {
  Skeleton sk = helper_skeleton();
  EXPECT_EQ(sk.node_count(), 10);
  EXPECT_EQ(sk.joint_count(), 7);
  EXPECT_EQ(sk.channel_count(), 6 + 3 + 2 + 3 + 1 + 3 + 3);
  const int first[] = {0, 6, 9, 11, 11, 14, 15, 18, 18, 21};
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(sk.nodes[i].first_channel, first[i]) << sk.nodes[i].name;
  EXPECT_EQ(sk.nodes[1].children, (std::vector<int>{2, 4}));
  EXPECT_EQ(sk.nodes[0].children, (std::vector<int>{1, 6}));
  // finalize() again recomputes rather than appends; a changed channel list is seen.
  sk.nodes[5].channels = rotation_channels("XYZ");
  sk.finalize();
  EXPECT_EQ(sk.nodes[1].children, (std::vector<int>{2, 4}));
  EXPECT_EQ(sk.channel_count(), 23);
  EXPECT_EQ(sk.nodes[6].first_channel, 17);
}

TEST(Skeleton, FindRootsAndChainToRootFirst) {
  Skeleton sk = helper_skeleton();
  EXPECT_EQ(sk.find("LArm"), 4);
  EXPECT_EQ(sk.find("Head_end"), 3);
  EXPECT_EQ(sk.find("Hips"), 0);
  EXPECT_EQ(sk.find("Prop"), 8);
  EXPECT_EQ(sk.find("nope"), -1);
  EXPECT_EQ(sk.find("larm"), -1);  // case-sensitive
  EXPECT_EQ(sk.roots(), (std::vector<int>{0, 8}));
  EXPECT_EQ(sk.chain_to(3), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(sk.chain_to(5), (std::vector<int>{0, 1, 4, 5}));
  EXPECT_EQ(sk.chain_to(7), (std::vector<int>{0, 6, 7}));
  EXPECT_EQ(sk.chain_to(0), (std::vector<int>{0}));
  EXPECT_EQ(sk.chain_to(9), (std::vector<int>{8, 9}));
}

TEST(Skeleton, EndEffectorsAreJointsWithOnlyEndSitesOrNoChildren) {
  Skeleton sk = helper_skeleton();
  // Head, RLeg and Prop end in End Sites; LHand has no children at all.
  EXPECT_EQ(sk.end_effectors(), (std::vector<int>{2, 5, 6, 8}));
}

TEST(Skeleton, LinkLengthIsOffsetNorm) {
  Skeleton sk = helper_skeleton();
  EXPECT_DOUBLE_EQ(sk.link_length(1), 10.0);
  EXPECT_DOUBLE_EQ(sk.link_length(4), 5.0);
  EXPECT_DOUBLE_EQ(sk.link_length(5), 0.0);
  EXPECT_DOUBLE_EQ(sk.link_length(6), std::sqrt(85.0));  // (-2, -9, 0)
  EXPECT_DOUBLE_EQ(sk.link_length(3), 4.0);              // an End Site's link
}

TEST(Kinematics, SkeletonHeightIsFrameZeroYExtentIncludingEndSites) {
  // Frame 0: Hips at (0, 20, 0), Spine Zrotation 180, all else 0. Y values:
  //   Hips 20, Spine 30, Head 30 + Rz180 (0, 8, 0) = 22, Head_end 22 - 4 = 18,
  //   LArm 30 (Rz180 (5, 0, 0) = (-5, 0, 0)), LHand 30, RLeg 20 - 9 = 11,
  //   RLeg_end 11 - 9 = 2, Prop 5, Prop_end 5.
  //   Extent: 30 - 2 = 28 (the minimum is an End Site; joints alone give 25,
  //   the rest pose gives 42 - 2 = 40).
  // Frame 1: Hips at y = 50, which would give a larger extent.
  Skeleton sk = helper_skeleton();
  std::vector<double> f0(21, 0.0);
  f0[1] = 20;
  f0[6] = 180;  // Spine Zrotation
  std::vector<double> f1(21, 0.0);
  f1[1] = 50;
  Clip clip = make_clip(sk, {f0, f1});
  EXPECT_NEAR(motion::skeleton_height(clip), 28.0, kTight);
  Clip empty = make_clip(sk, {});
  EXPECT_EQ(motion::skeleton_height(empty), 0.0);
}

TEST(Kinematics, WorldPositionsRangeIsFrameMajor) {
  Skeleton sk = helper_skeleton();
  std::vector<std::vector<double>> rows;
  for (int f = 0; f < 4; ++f) {
    std::vector<double> r(21, 0.0);
    for (std::size_t c = 0; c < r.size(); ++c) r[c] = 7.0 * f + 3.0 * static_cast<double>(c);
    rows.push_back(r);
  }
  Clip clip = make_clip(sk, rows);
  const std::size_t nodes = 10;
  auto range = motion::world_positions(clip, 1, 3);
  ASSERT_TRUE(range.ok()) << range.status().message();
  ASSERT_EQ(range->size(), 3 * nodes);
  for (int f = 1; f <= 3; ++f) {
    std::vector<Eigen::Vector3d> one = motion::world_positions(clip, f);
    for (std::size_t n = 0; n < nodes; ++n) {
      EXPECT_EQ((*range)[static_cast<std::size_t>(f - 1) * nodes + n], one[n]) << "frame " << f << " node " << n;
    }
  }
  // Frames differ, so a wrong layout cannot pass by accident.
  EXPECT_GT(((*range)[0] - (*range)[nodes]).norm(), 1.0);
  auto single = motion::world_positions(clip, 2, 2);
  ASSERT_TRUE(single.ok());
  ASSERT_EQ(single->size(), nodes);
  EXPECT_EQ((*single)[4], motion::world_positions(clip, 2)[4]);
  auto all = motion::world_positions(clip, 0, 3);
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->size(), 4 * nodes);
}

TEST(Kinematics, WorldPositionsRangeRejectsBadRanges) {
  Clip clip = make_clip(helper_skeleton(), {std::vector<double>(21, 0.0), std::vector<double>(21, 1.0)});
  struct Bad {
    int from, to;
  };
  for (Bad b : {Bad{1, 0}, Bad{0, 2}, Bad{-1, 1}, Bad{2, 2}, Bad{-1, -1}, Bad{5, 3}}) {
    auto r = motion::world_positions(clip, b.from, b.to);
    EXPECT_FALSE(r.ok()) << b.from << ".." << b.to;
    EXPECT_EQ(r.status().code(), motion::ErrorCode::kInvalidArgument) << b.from << ".." << b.to;
    EXPECT_FALSE(r.status().message().empty());
  }
  Clip empty = make_clip(helper_skeleton(), {});
  auto r = motion::world_positions(empty, 0, 0);
  EXPECT_EQ(r.status().code(), motion::ErrorCode::kInvalidArgument);
}

// ---------------------------------------------------------------------------
// The corpus against the independent forward kinematics above.

TEST(KinematicsCorpus, WorldPositionsMatchIndependentForwardKinematics) {
  MOTION_REQUIRE_CORPUS();
  const std::vector<std::string> files = motion_test::corpus_files();
  ASSERT_FALSE(files.empty());
  std::size_t checked = 0;
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    motion::StatusOr<Clip> clip = motion::read_bvh_file(path);
    ASSERT_TRUE(clip.ok()) << clip.status().message();
    ASSERT_GT(clip->frames, 0);
    const double height = motion::skeleton_height(*clip);
    const double tol = 1e-9 * (1.0 + height);
    // Frames 0, 50, 100, ... and the last one.
    std::vector<int> frames;
    for (int f = 0; f < clip->frames - 1; f += 50) frames.push_back(f);
    frames.push_back(clip->frames - 1);
    for (int f : frames) {
      const std::vector<M4> ref = reference_world(*clip, f);
      const std::vector<Eigen::Vector3d> got = motion::world_positions(*clip, f);
      ASSERT_EQ(got.size(), ref.size());
      std::vector<motion::Transform> tr;
      motion::world_transforms(clip->skeleton, clip->frame(f), clip->position_rule, &tr);
      for (std::size_t n = 0; n < ref.size(); ++n) {
        const double d = std::hypot(got[n].x() - ref[n][3], got[n].y() - ref[n][7], got[n].z() - ref[n][11]);
        ASSERT_LE(d, tol) << "frame " << f << " node " << clip->skeleton.nodes[n].name;
        for (std::size_t i = 0; i < 3; ++i) {
          for (std::size_t j = 0; j < 3; ++j) {
            ASSERT_NEAR(tr[n].rotation(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)), ref[n][i * 4 + j],
                        1e-12)
                << "world rotation, frame " << f << " node " << clip->skeleton.nodes[n].name;
          }
        }
        ++checked;
      }
    }
    // Range form agrees with the single-frame form on the last sampled frames.
    const int from = frames.size() > 1 ? frames[frames.size() - 2] : 0;
    auto range = motion::world_positions(*clip, from, clip->frames - 1);
    ASSERT_TRUE(range.ok());
    const std::size_t nodes = static_cast<std::size_t>(clip->skeleton.node_count());
    std::vector<Eigen::Vector3d> last = motion::world_positions(*clip, clip->frames - 1);
    for (std::size_t n = 0; n < nodes; ++n) {
      EXPECT_EQ((*range)[static_cast<std::size_t>(clip->frames - 1 - from) * nodes + n], last[n]);
    }
    EXPECT_GT(height, 0.0);
  }
  EXPECT_GT(checked, 0u);
}

}  // namespace
