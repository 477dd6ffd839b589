#include "codecs/channel_coding_shared.h"

#include <cmath>

#include "quant/decimal.h"

namespace motion::codecs {

std::vector<int> channel_classes(const Skeleton& sk) {
  std::vector<int> classes(static_cast<std::size_t>(sk.channel_count()));
  for (const Node& n : sk.nodes) {
    for (std::size_t i = 0; i < n.channels.size(); ++i) {
      int cls = is_rotation(n.channels[i]) ? kRotation : (n.parent < 0 ? kRootPosition : kPosition);
      classes[static_cast<std::size_t>(n.first_channel) + i] = cls;
    }
  }
  return classes;
}

std::int64_t exception_history_value(double v, int scale) {
  if (!std::isfinite(v)) return 0;
  const double x = v * quant::pow10_exact(scale);
  if (!(std::fabs(x) < 4.0e18)) return 0;
  return std::llround(x);
}

std::int64_t predict_at(const History& h, int k, int order) {
  std::int64_t n[3];
  for (int i = 0; i < h.have; ++i) n[i] = h.k[i] == k ? h.n[i] : quant::rescale(h.n[i], h.k[i], k);
  return predict_polynomial(n, h.have, order);
}

}  // namespace motion::codecs
