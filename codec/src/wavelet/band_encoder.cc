#include "wavelet/band_encoder.h"

#include <memory>

#include "entropy/range_encoder.h"
#include "entropy/residual_encoder.h"
#include "stream/chunk_framing.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

}  // namespace

std::vector<std::uint8_t> encode_wavelet_chunk(const WaveletSegment& ws, int level,
                                               const std::vector<WaveletTrack>& tracks,
                                               const std::vector<std::vector<std::int64_t>>& q,
                                               const std::vector<const std::vector<double>*>& signals) {
  entropy::RangeEncoder rc;
  const int b = band_of_chunk(ws, level);
  if (b >= 0) {
    auto models = std::make_unique<WaveletModels>();
    for (std::size_t t = 0; t < tracks.size(); ++t) {
      int prev = 0;
      for (int k = 0; k < ws.band_size[at(b)]; ++k) {
        // The approximation band is a coarse copy of the signal: code its differences.
        const std::size_t i = at(ws.band_start[at(b)] + k);
        const std::int64_t r = b == 0 && k > 0 ? q[t][i] - q[t][i - 1] : q[t][i];
        entropy::encode_residual(rc, models->m[tracks[t].klass][prev][parent_class(ws, b, q[t], k)], r);
        prev = entropy::residual_bucket(r);
      }
    }
  }
  return with_checksum(signals_checksum(signals), rc.finish());
}

}  // namespace motion::codecs
