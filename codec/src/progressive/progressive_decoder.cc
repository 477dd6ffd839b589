#include "progressive/progressive_decoder.h"

#include <algorithm>
#include <string>

#include "wavelet/band_decoder.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

}  // namespace

int last_layer_read(const stream::StreamHeader& h, int layer) {
  return std::min(std::max(layer, 0), static_cast<int>(h.layers) - 1);
}

StatusOr<std::vector<std::vector<double>>> decode_progressive_segment(
    const stream::StreamHeader& h, const ProgressiveSetup& setup, int segment, int level, int layer,
    const std::function<StatusOr<std::pair<const std::uint8_t*, std::size_t>>(int level, int layer)>& chunk) {
  // In the original clip's frames and levels (Geometry).
  const Geometry& g = setup.geometry;
  const int base = g.base;
  const int first = segment * static_cast<int>(g.segment_frames);
  const int frames = std::min(static_cast<int>(g.segment_frames), static_cast<int>(g.frames) - first);
  const WaveletSegment ws = wavelet_segment(frames, h.levels + base);
  const std::vector<bool> roi = roi_coefficients(ws, local_roi(setup.roi_frames, first, frames));
  const std::vector<std::int64_t> ratios = layer_ratios(h);
  const int top = last_layer_read(h, layer);
  const std::size_t tracks = setup.tracks.size();
  // sum: the coefficients of layers 0..j; d: layer j's values.
  std::vector<std::vector<std::int64_t>> sum(tracks, std::vector<std::int64_t>(at(frames), 0));
  std::vector<std::vector<std::vector<double>>> recon(tracks);
  for (int j = 0; j <= top; ++j) {
    std::vector<std::vector<std::int64_t>> d(tracks, std::vector<std::int64_t>(at(frames), 0));
    const std::vector<std::vector<std::int64_t>> earlier = j > 0 ? sum : std::vector<std::vector<std::int64_t>>();
    // A layer's values times its ratio stay within the coefficients' range.
    const std::int64_t limit = kWaveletCoefficientLimit / ratios[at(j)];
    std::vector<std::uint32_t> crcs;
    for (int l = h.levels; l >= level; --l) {
      MOTION_ASSIGN_OR_RETURN(const auto bytes, chunk(l, j));
      const auto [data, size] = bytes;
      const stream::ChunkEntry& c = h.chunks[progressive_chunk(h, segment, l, j)];
      MOTION_ASSIGN_OR_RETURN(std::uint32_t crc, decode_wavelet_chunk(ws, l + base, setup.tracks, data, size, c.offset,
                                                                      c.coder, &d, j > 0 ? &earlier : nullptr, limit));
      crcs.push_back(crc);
    }
    add_layer(sum, d, ratios[at(j)]);
    for (std::size_t t = 0; t < tracks; ++t) {
      recon[t] = reconstruct_track(ws, setup.tracks[t], roi, setup.shift, sum[t], level + base);
    }
    for (int l = h.levels; l >= level; --l) {
      std::vector<const std::vector<double>*> signals;
      for (const auto& r : recon) signals.push_back(&r[at(l - level)]);
      if (signals_checksum(signals) != crcs[at(h.levels - l)]) {
        const stream::ChunkEntry& c = h.chunks[progressive_chunk(h, segment, l, j)];
        return Status(ErrorCode::kChecksum, "stream offset " + std::to_string(c.offset) +
                                                ": the decoded values of level " + std::to_string(l) +
                                                (h.layers > 1 ? ", layer " + std::to_string(j) : "") + " of segment " +
                                                std::to_string(segment) + " do not match their checksum");
      }
    }
  }
  std::vector<std::vector<double>> out;
  for (auto& r : recon) out.push_back(std::move(r[0]));
  return out;
}

}  // namespace motion::codecs
