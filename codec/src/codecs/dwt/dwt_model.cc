#include "codecs/dwt/dwt_model.h"

#include <cmath>

namespace motion::codecs {

ProgressiveSetup dwt_setup(const Skeleton& sk, double step, const std::vector<int>& exponents) {
  ProgressiveSetup setup;
  for (const Node& n : sk.nodes) {
    for (Channel c : n.channels) {
      const std::size_t k = setup.tracks.size();
      setup.tracks.push_back(WaveletTrack{is_rotation(c) ? 1 : 0, step * std::exp2(exponents[k] / 4.0), false});
    }
  }
  return setup;
}

}  // namespace motion::codecs
