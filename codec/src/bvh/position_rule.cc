// The per-file choice between the two readings of position channels (docs/bvh.md).
#include <cmath>

#include "motion/bvh.h"

namespace motion {

PositionRule detect_position_rule(const Clip& clip) {
  if (clip.frames < 1) return PositionRule::kAdd;
  const Skeleton& sk = clip.skeleton;
  const double* row = clip.frame(0);
  int with_position = 0;
  int repeating = 0;
  // A joint repeats its OFFSET when its frame-0 position channels lie nearer
  // the OFFSET than the origin (robust to a lossy decode's small errors);
  // joints at a zero OFFSET read the same under both rules and say nothing.
  for (const Node& n : sk.nodes) {
    if (n.parent < 0 || n.is_end_site || !(n.offset.norm() > 0)) continue;
    bool has = false;
    Eigen::Vector3d p = n.offset;
    for (std::size_t i = 0; i < n.channels.size(); ++i) {
      Channel c = n.channels[i];
      if (!is_position(c)) continue;
      has = true;
      p[channel_axis(c)] = row[n.first_channel + static_cast<int>(i)];
    }
    if (has) {
      ++with_position;
      if ((p - n.offset).norm() < p.norm()) ++repeating;
    }
  }
  // No evidence (only roots carry positions): "add", under which a root's OFFSET
  // is its rest position. With evidence: "replace" when at least half repeat.
  if (with_position == 0) return PositionRule::kAdd;
  return 2 * repeating >= with_position ? PositionRule::kReplace : PositionRule::kAdd;
}

}  // namespace motion
