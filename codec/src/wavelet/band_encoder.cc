#include "wavelet/band_encoder.h"

#include <memory>

#include "entropy/range_encoder.h"
#include "entropy/rans_encoder.h"
#include "entropy/residual_encoder.h"
#include "stream/chunk_framing.h"
#include "stream/stream_header.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

// Calls code(track, k, r, prev_bucket) for every residual of band b in coding order.
template <typename Code>
void for_each_residual(const WaveletSegment& ws, int b, const std::vector<WaveletTrack>& tracks,
                       const std::vector<std::vector<std::int64_t>>& q, bool refinement, Code code) {
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    int prev = 0;
    for (int k = 0; k < ws.band_size[at(b)]; ++k) {
      // The approximation band is a coarse copy of the signal: code its
      // differences (a refinement layer's values are not smooth).
      const std::size_t i = at(ws.band_start[at(b)] + k);
      const std::int64_t r = b == 0 && k > 0 && !refinement ? q[t][i] - q[t][i - 1] : q[t][i];
      code(t, k, r, prev);
      prev = entropy::residual_bucket(r);
    }
  }
}

using Layers = std::vector<std::vector<std::int64_t>>;

const std::vector<std::int64_t>* track_of(const Layers* earlier, std::size_t t) {
  return earlier ? &(*earlier)[t] : nullptr;
}

std::vector<std::uint8_t> range_coded(const WaveletSegment& ws, int b, const std::vector<WaveletTrack>& tracks,
                                      const Layers& q, const Layers* earlier) {
  entropy::RangeEncoder rc;
  if (b >= 0) {
    auto models = std::make_unique<WaveletModels>();
    for_each_residual(ws, b, tracks, q, earlier != nullptr, [&](std::size_t t, int k, std::int64_t r, int prev) {
      const auto [first, second] = wavelet_range_model(ws, b, q[t], track_of(earlier, t), k, prev);
      entropy::encode_residual(rc, models->m[tracks[t].klass][first][second], r);
    });
  }
  return rc.finish();
}

std::vector<std::uint8_t> rans_coded(const WaveletSegment& ws, int b, const std::vector<WaveletTrack>& tracks,
                                     const Layers& q, const Layers* earlier) {
  entropy::RansEncoder rans(kWaveletRansContexts);
  for_each_residual(ws, b, tracks, q, earlier != nullptr, [&](std::size_t t, int k, std::int64_t r, int prev) {
    rans.encode(wavelet_chunk_rans_context(ws, b, tracks[t].klass, track_of(earlier, t), k, prev), r);
  });
  return rans.finish();
}

}  // namespace

CodedChunk encode_wavelet_chunk(const WaveletSegment& ws, int level, const std::vector<WaveletTrack>& tracks,
                                const std::vector<std::vector<std::int64_t>>& q,
                                const std::vector<const std::vector<double>*>& signals, bool favour_speed,
                                const Layers* earlier) {
  const std::uint32_t crc = signals_checksum(signals);
  const int b = band_of_chunk(ws, level);
  CodedChunk out;
  if (b < 0) {
    out.bytes = with_checksum(crc, range_coded(ws, b, tracks, q, earlier));
    return out;
  }
  std::vector<std::uint8_t> rans = rans_coded(ws, b, tracks, q, earlier);
  if (!favour_speed) {
    std::vector<std::uint8_t> range = range_coded(ws, b, tracks, q, earlier);
    if (range.size() <= rans.size()) {
      out.bytes = with_checksum(crc, range);
      return out;
    }
  }
  out.bytes = with_checksum(crc, rans);
  out.coder = stream::kCoderRans;
  return out;
}

}  // namespace motion::codecs
