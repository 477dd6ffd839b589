#include "quant/step_hierarchy.h"

#include <algorithm>
#include <cmath>

namespace motion::codecs {

std::vector<double> node_reaches(const Skeleton& sk) {
  std::vector<double> reach(static_cast<std::size_t>(sk.node_count()), 0.0);
  for (int i = sk.node_count() - 1; i >= 0; --i) {
    const Node& n = sk.nodes[static_cast<std::size_t>(i)];
    if (n.parent >= 0) {
      double& pr = reach[static_cast<std::size_t>(n.parent)];
      pr = std::max(pr, reach[static_cast<std::size_t>(i)] + n.offset.norm());
    }
  }
  return reach;
}

double reference_arm(const Skeleton& sk, const std::vector<double>& reaches) {
  double ref = 0;
  for (int r : sk.roots()) ref = std::max(ref, reaches[static_cast<std::size_t>(r)]);
  return std::max(ref * 0.5, 1e-9);
}

int step_exponent(double ref, double arm) {
  const double a = std::max(arm, ref * 1e-3);
  return static_cast<int>(std::lround(4.0 * std::log2(std::clamp(ref / a, 1.0 / 16.0, 16.0))));
}

}  // namespace motion::codecs
