// Error metrics (paper eq. 25-28, docs/method.md#measures) on hand-made clips.
#include "motion/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "motion/skeleton.h"
#include "motion/status.h"
#include "test_support.h"

namespace {

using motion::Channel;
using motion::Clip;
using motion::ErrorReport;
using motion::Skeleton;

constexpr double kTight = 1e-12;

using motion_test::add_end_site;
using motion_test::add_joint;

using motion_test::make_clip;

const std::vector<Channel> kPosZXY = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                                      Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
const std::vector<Channel> kZXY = {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};

// Two hierarchies, the unaffected one first:
// 0 B (root, Zrotation Xrotation Yrotation)   OFFSET (50, 0, 0)
// 1   B_end                                   (0, 1, 0)
// 2 A (root, 6 channels)                      (0, 0, 0)
// 3   Arm (3 channels)                        (0, 10, 0)
// 4     Arm_end                               (0, 5, 0)
// Channel columns: B 0..2, A 3..8 (positions 3..5), Arm 9..11.
Skeleton two_root_skeleton() {
  Skeleton sk;
  int b = add_joint(&sk, "B", -1, 50, 0, 0, kZXY);
  add_end_site(&sk, b, 0, 1, 0);
  int a = add_joint(&sk, "A", -1, 0, 0, 0, kPosZXY);
  int arm = add_joint(&sk, "Arm", a, 0, 10, 0, kZXY);
  add_end_site(&sk, arm, 0, 5, 0);
  sk.finalize();
  return sk;
}

// Four frames with varied but arbitrary values.
std::vector<std::vector<double>> base_rows() {
  std::vector<std::vector<double>> rows;
  for (int f = 0; f < 4; ++f) {
    const double t = static_cast<double>(f);
    rows.push_back({10 * t, 5 - t, 3 * t, 1 + t, 2 - t, 3 * t, 4 + t, 7 * t, -20 * t, 15 * t, -8, 2 * t});
  }
  return rows;
}

TEST(Metrics, IdenticalClipsGiveZeroErrors) {
  Clip a = make_clip(two_root_skeleton(), base_rows());
  auto r = motion::compare_clips(a, a);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->frames, 4);
  EXPECT_EQ(r->mean_position_error, 0.0);
  EXPECT_EQ(r->max_position_error, 0.0);
  EXPECT_EQ(r->mean_angle_error, 0.0);
  ASSERT_EQ(r->per_node.size(), 5u);
  for (std::size_t i = 0; i < r->per_node.size(); ++i) {
    EXPECT_EQ(r->per_node[i].node, static_cast<int>(i));
    EXPECT_EQ(r->per_node[i].mean_position_error, 0.0);
    EXPECT_EQ(r->per_node[i].max_position_error, 0.0);
  }
}

TEST(Metrics, RootTranslationOfThreeFourZeroInOneFrameGivesFive) {
  // Root A moves by (3, 4, 0) in frame 2 only: A, Arm and Arm_end (3 of the 5
  // nodes) are 5 away in that frame, B and B_end unaffected.
  //   max = 5 at frame 2, node A (index 2, the first node reaching it)
  //   mean over frames and nodes = 5 * 3 / (4 * 5) = 0.75
  //   per node: 5 / 4 = 1.25 for A, Arm, Arm_end; 0 for B, B_end
  //   angle error 0 (position channels do not count)
  Skeleton sk = two_root_skeleton();
  std::vector<std::vector<double>> rows = base_rows();
  // No rotation on A and Arm in frame 2, so the positions there are exact
  // integers and every affected node is exactly 5 away.
  for (std::size_t c = 6; c < 12; ++c) rows[2][c] = 0.0;
  Clip original = make_clip(sk, rows);
  rows[2][3] += 3;
  rows[2][4] += 4;
  Clip decoded = make_clip(sk, rows);
  auto r = motion::compare_clips(original, decoded);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_NEAR(r->max_position_error, 5.0, kTight);
  EXPECT_EQ(r->max_frame, 2);
  EXPECT_EQ(r->max_node, 2);
  EXPECT_NEAR(r->mean_position_error, 5.0 * 3 / (4 * 5), kTight);
  EXPECT_EQ(r->mean_angle_error, 0.0);
  ASSERT_EQ(r->per_node.size(), 5u);
  const double expected_mean[] = {0, 0, 1.25, 1.25, 1.25};
  for (std::size_t i = 0; i < 5; ++i) {
    SCOPED_TRACE(sk.nodes[i].name);
    EXPECT_NEAR(r->per_node[i].mean_position_error, expected_mean[i], kTight);
    EXPECT_NEAR(r->per_node[i].max_position_error, expected_mean[i] > 0 ? 5.0 : 0.0, kTight);
    if (expected_mean[i] > 0) {
      EXPECT_EQ(r->per_node[i].max_frame, 2);
    }
  }
  // Per frame: only frame 2 moves; there 3 of the 5 nodes are 5 away (max 5, mean 3).
  ASSERT_EQ(r->frame_max_position_error.size(), 4u);
  ASSERT_EQ(r->frame_mean_position_error.size(), 4u);
  for (std::size_t f = 0; f < 4; ++f) {
    SCOPED_TRACE(f);
    EXPECT_NEAR(r->frame_max_position_error[f], f == 2 ? 5.0 : 0.0, kTight);
    EXPECT_NEAR(r->frame_mean_position_error[f], f == 2 ? 3.0 : 0.0, kTight);
  }
}

TEST(Metrics, PerNodeMeansFollowEquation25) {
  // A single chain: root R (Zrotation) at the origin, joint J at OFFSET
  // (0, 2, 0) (Zrotation), End Site at (0, 1, 0) from J. Original: all angles
  // 0. Decoded, 3 frames:
  //   frame 0: identical                            -> J 0,          J_end 0
  //   frame 1: R Zrotation 90: J at (-2, 0, 0), end at (-3, 0, 0)
  //            vs (0, 2, 0), (0, 3, 0)               -> J 2 sqrt 2,   J_end 3 sqrt 2
  //   frame 2: J Zrotation 180: end at (0, 1, 0) vs (0, 3, 0) -> J 0, J_end 2
  // Means over frames: R 0; J 2 sqrt 2 / 3; J_end (3 sqrt 2 + 2) / 3.
  // Mean over frames and nodes: (5 sqrt 2 + 2) / 9; max 3 sqrt 2 at frame 1, J_end.
  // Angle error: 2 channels x 3 frames, |differences| 0+0, 90+0, 0+180 -> 270 / 6 = 45.
  Skeleton sk;
  int root = add_joint(&sk, "R", -1, 0, 0, 0, {Channel::kZrotation});
  int j = add_joint(&sk, "J", root, 0, 2, 0, {Channel::kZrotation});
  int e = add_end_site(&sk, j, 0, 1, 0);
  Clip original = make_clip(sk, {{0, 0}, {0, 0}, {0, 0}});
  Clip decoded = make_clip(sk, {{0, 0}, {90, 0}, {0, 180}});
  auto r = motion::compare_clips(original, decoded);
  ASSERT_TRUE(r.ok()) << r.status().message();
  const double s2 = std::sqrt(2.0);
  EXPECT_NEAR(r->per_node[static_cast<std::size_t>(root)].mean_position_error, 0.0, kTight);
  EXPECT_NEAR(r->per_node[static_cast<std::size_t>(j)].mean_position_error, 2 * s2 / 3, kTight);
  EXPECT_NEAR(r->per_node[static_cast<std::size_t>(e)].mean_position_error, (3 * s2 + 2) / 3, kTight);
  EXPECT_NEAR(r->per_node[static_cast<std::size_t>(j)].max_position_error, 2 * s2, kTight);
  EXPECT_EQ(r->per_node[static_cast<std::size_t>(j)].max_frame, 1);
  EXPECT_NEAR(r->per_node[static_cast<std::size_t>(e)].max_position_error, 3 * s2, kTight);
  EXPECT_EQ(r->per_node[static_cast<std::size_t>(e)].max_frame, 1);
  EXPECT_NEAR(r->mean_position_error, (5 * s2 + 2) / 9, kTight);
  EXPECT_NEAR(r->max_position_error, 3 * s2, kTight);
  EXPECT_EQ(r->max_frame, 1);
  EXPECT_EQ(r->max_node, e);
  EXPECT_NEAR(r->mean_angle_error, 45.0, kTight);
}

TEST(Metrics, AngleErrorWrapsAround360) {
  // One joint, Zrotation Xrotation Yrotation, one frame each case:
  //   359 vs 1 -> 2 degrees (not 358); -179 vs 179 -> 2; 10 vs 20 -> 10.
  // Mean over the 3 channels: (2 + 2 + 10) / 3.
  // A position channel differing by 1000 does not enter the angle error.
  Skeleton sk;
  add_joint(&sk, "R", -1, 0, 0, 0,
            {Channel::kXposition, Channel::kZrotation, Channel::kXrotation, Channel::kYrotation});
  Clip original = make_clip(sk, {{0, 359, -179, 10}});
  Clip decoded = make_clip(sk, {{1000, 1, 179, 20}});
  auto r = motion::compare_clips(original, decoded);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_NEAR(r->mean_angle_error, 14.0 / 3.0, kTight);
  // The single-channel case, both directions: exactly 2.
  Skeleton s1;
  add_joint(&s1, "R", -1, 0, 0, 0, {Channel::kZrotation});
  auto r1 = motion::compare_clips(make_clip(s1, {{359}}), make_clip(s1, {{1}}));
  auto r2 = motion::compare_clips(make_clip(s1, {{1}}), make_clip(s1, {{359}}));
  auto r3 = motion::compare_clips(make_clip(s1, {{720 + 5}}), make_clip(s1, {{-5}}));
  ASSERT_TRUE(r1.ok() && r2.ok() && r3.ok());
  EXPECT_NEAR(r1->mean_angle_error, 2.0, kTight);
  EXPECT_NEAR(r2->mean_angle_error, 2.0, kTight);
  EXPECT_NEAR(r3->mean_angle_error, 10.0, kTight);
}

TEST(Metrics, EndEffectorsAreTheSkeletonsEndEffectorsWithTheirErrors) {
  // two_root_skeleton's end effectors are B (0) and Arm (3). Rotate A's
  // Zrotation by 90 in frame 1: Arm moves from (a, 10, 0) to (a - 10, 0, 0)
  // relative to A, i.e. 10 sqrt 2; B stays.
  Skeleton sk = two_root_skeleton();
  ASSERT_EQ(sk.end_effectors(), (std::vector<int>{0, 3}));
  std::vector<std::vector<double>> rows(3, std::vector<double>(12, 0.0));
  Clip original = make_clip(sk, rows);
  rows[1][6] = 90;  // A Zrotation
  Clip decoded = make_clip(sk, rows);
  auto r = motion::compare_clips(original, decoded);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->end_effectors.size(), 2u);
  EXPECT_EQ(r->end_effectors[0].node, 0);
  EXPECT_EQ(r->end_effectors[1].node, 3);
  EXPECT_EQ(r->end_effectors[0].mean_position_error, 0.0);
  EXPECT_NEAR(r->end_effectors[1].max_position_error, 10 * std::sqrt(2.0), kTight);
  EXPECT_EQ(r->end_effectors[1].max_frame, 1);
  EXPECT_NEAR(r->end_effectors[1].mean_position_error, 10 * std::sqrt(2.0) / 3, kTight);
  for (const motion::NodeError& ne : r->end_effectors) {
    const motion::NodeError& pn = r->per_node[static_cast<std::size_t>(ne.node)];
    EXPECT_EQ(ne.mean_position_error, pn.mean_position_error);
    EXPECT_EQ(ne.max_position_error, pn.max_position_error);
    EXPECT_EQ(ne.max_frame, pn.max_frame);
  }
}

TEST(Metrics, MismatchedSkeletonsOrFrameCountsAreRejected) {
  Skeleton sk = two_root_skeleton();
  Clip a = make_clip(sk, base_rows());

  Skeleton moved = sk;
  moved.nodes[3].offset.y() = 10.000000000000002;  // bit-exact comparison
  Skeleton renamed = sk;
  renamed.nodes[3].name = "Arm2";
  Skeleton rechanneled = sk;
  rechanneled.nodes[3].channels = {Channel::kXrotation, Channel::kZrotation, Channel::kYrotation};
  Skeleton fewer = sk;
  fewer.nodes.pop_back();
  for (const Skeleton& other : {moved, renamed, rechanneled, fewer}) {
    Clip b = make_clip(other, base_rows());
    auto r = motion::compare_clips(a, b);
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), motion::ErrorCode::kSkeletonMismatch);
    auto back = motion::compare_clips(b, a);
    EXPECT_EQ(back.status().code(), motion::ErrorCode::kSkeletonMismatch);
  }
  std::vector<std::vector<double>> rows = base_rows();
  rows.pop_back();
  Clip shorter = make_clip(sk, rows);
  auto r = motion::compare_clips(a, shorter);
  EXPECT_EQ(r.status().code(), motion::ErrorCode::kSkeletonMismatch);
  EXPECT_FALSE(r.status().message().empty());
  EXPECT_EQ(motion::compare_clips(shorter, a).status().code(), motion::ErrorCode::kSkeletonMismatch);
}

}  // namespace
