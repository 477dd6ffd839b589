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
  for (const Node& n : sk.nodes) {
    if (n.parent < 0 || n.is_end_site) continue;
    bool has = false;
    bool repeats = true;
    for (std::size_t i = 0; i < n.channels.size(); ++i) {
      Channel c = n.channels[i];
      if (!is_position(c)) continue;
      has = true;
      double off = n.offset[channel_axis(c)];
      double v = row[n.first_channel + static_cast<int>(i)];
      if (!(std::fabs(v - off) <= 1e-3 * (1.0 + std::fabs(off)))) repeats = false;
    }
    if (has) {
      ++with_position;
      if (repeats) ++repeating;
    }
  }
  // No evidence (only roots carry positions): "add", under which a root's OFFSET
  // is its rest position. With evidence: "replace" when at least half repeat.
  if (with_position == 0) return PositionRule::kAdd;
  return 2 * repeating >= with_position ? PositionRule::kReplace : PositionRule::kAdd;
}

}  // namespace motion
