// The decimals a decoded stream's values print with (motion/bvh_precision.h).
//
// Rounding a value to d decimals changes it by at most h(d) = 0.5 x 10^-d.
// A position channel's change moves its node and everything below it by at
// most h (a rotation above cannot lengthen it). A rotation channel's change of
// h degrees (h pi/180 radians) at node a moves a point at distance r from a by
// at most r h pi/180. So a point below node a, at most r_a from it, moves by at
// most the sum over the chain from the root to it of
//   P h(d_pos) + A h(d_rot) pi/180,
// P the position channels on the chain, A the sum of (rotation channels of a)
// x (r_a + shell) over its nodes a; r_a is the longest path from a down to any
// descendant, each link at its longest over the clip (position channels make a
// link vary). The shell term covers the virtual points at distance `shell`
// from each joint that max-error streams also bound. Each kind gets half the
// budget fraction x bound, and the fewest decimals that fit it.
#include <algorithm>
#include <cmath>

#include "motion/bvh_precision.h"
#include "motion/kinematics.h"

namespace motion {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The fewest decimals d with weight x 0.5 x 10^-d <= budget (kExactDecimals
// past kMaxPrintDecimals, 0 when nothing is weighted).
int decimals_for(double weight, double budget) {
  if (weight <= 0) return 0;
  double h = 0.5;
  for (int d = 0; d <= kMaxPrintDecimals; ++d, h /= 10) {
    if (weight * h <= budget) return d;
  }
  return kExactDecimals;
}

// Each node's longest local translation over the clip (|offset| unless it has
// position channels).
std::vector<double> longest_links(const Clip& clip) {
  const Skeleton& sk = clip.skeleton;
  std::vector<double> link(sk.nodes.size(), 0.0);
  for (std::size_t n = 0; n < sk.nodes.size(); ++n) {
    const Node& node = sk.nodes[n];
    link[n] = node.offset.norm();
    if (std::none_of(node.channels.begin(), node.channels.end(), is_position)) continue;
    const std::size_t rows =
        clip.channel_count() > 0 ? clip.values.size() / static_cast<std::size_t>(clip.channel_count()) : 0;
    for (int f = 0; f < clip.frames && static_cast<std::size_t>(f) < rows; ++f) {
      link[n] = std::max(link[n], local_translation(node, clip.frame(f), clip.position_rule).norm());
    }
  }
  return link;
}

}  // namespace

BvhPrecision precision_for_bound(const Clip& clip, double bound, double shell, double fraction) {
  if (!(bound > 0) || !std::isfinite(bound) || !(fraction > 0)) return BvhPrecision{};
  const Skeleton& sk = clip.skeleton;
  const std::vector<double> link = longest_links(clip);
  // reach[a]: the longest path from a down to a descendant (children follow parents).
  std::vector<double> reach(sk.nodes.size(), 0.0);
  for (std::size_t n = sk.nodes.size(); n-- > 0;) {
    const int parent = sk.nodes[n].parent;
    if (parent >= 0) {
      const auto p = static_cast<std::size_t>(parent);
      reach[p] = std::max(reach[p], reach[n] + link[n]);
    }
  }
  const double arm = std::max(shell, 0.0);
  std::vector<double> pos_weight(sk.nodes.size(), 0.0);
  std::vector<double> rot_weight(sk.nodes.size(), 0.0);
  double worst_pos = 0.0;
  double worst_rot = 0.0;
  for (std::size_t n = 0; n < sk.nodes.size(); ++n) {
    const Node& node = sk.nodes[n];
    const int parent = node.parent;
    const auto positions = std::count_if(node.channels.begin(), node.channels.end(), is_position);
    const auto rotations = static_cast<std::ptrdiff_t>(node.channels.size()) - positions;
    pos_weight[n] = static_cast<double>(positions) + (parent >= 0 ? pos_weight[static_cast<std::size_t>(parent)] : 0);
    rot_weight[n] = static_cast<double>(rotations) * (reach[n] + arm) +
                    (parent >= 0 ? rot_weight[static_cast<std::size_t>(parent)] : 0);
    worst_pos = std::max(worst_pos, pos_weight[n]);
    worst_rot = std::max(worst_rot, rot_weight[n]);
  }
  const double budget = fraction * bound / 2;
  BvhPrecision p;
  p.position_decimals = decimals_for(worst_pos, budget);
  p.rotation_decimals = decimals_for(worst_rot * kPi / 180, budget);
  return p;
}

BvhPrecision stream_precision(const StreamInfo& info, const Clip& clip) {
  switch (info.mode) {
    case CodingMode::kLossless: return BvhPrecision{};
    case CodingMode::kMaxError: return precision_for_bound(clip, info.max_error, info.shell);
    case CodingMode::kStep: return precision_for_bound(clip, info.step, 0.0);
  }
  return BvhPrecision{};
}

}  // namespace motion
