#include "progressive/progressive_decoder.h"

#include <algorithm>
#include <string>

#include "wavelet/band_decoder.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

}  // namespace

StatusOr<std::vector<std::vector<double>>> decode_progressive_segment(
    const stream::StreamHeader& h, const ProgressiveSetup& setup, int segment, int level,
    const std::function<StatusOr<std::pair<const std::uint8_t*, std::size_t>>(int level)>& chunk) {
  // In the original clip's frames and levels (Geometry).
  const Geometry& g = setup.geometry;
  const int base = g.base;
  const int first = segment * static_cast<int>(g.segment_frames);
  const int frames = std::min(static_cast<int>(g.segment_frames), static_cast<int>(g.frames) - first);
  const WaveletSegment ws = wavelet_segment(frames, h.levels + base);
  const std::vector<bool> roi = roi_coefficients(ws, local_roi(setup.roi_frames, first, frames));
  std::vector<std::vector<std::int64_t>> q(setup.tracks.size(), std::vector<std::int64_t>(at(frames), 0));
  std::vector<std::uint32_t> crcs;
  for (int l = h.levels; l >= level; --l) {
    MOTION_ASSIGN_OR_RETURN(const auto bytes, chunk(l));
    const auto [data, size] = bytes;
    const stream::ChunkEntry& c = h.chunks[progressive_chunk(h, segment, l)];
    MOTION_ASSIGN_OR_RETURN(std::uint32_t crc,
                            decode_wavelet_chunk(ws, l + base, setup.tracks, data, size, c.offset, c.coder, &q));
    crcs.push_back(crc);
  }
  std::vector<std::vector<std::vector<double>>> recon(setup.tracks.size());
  for (std::size_t t = 0; t < setup.tracks.size(); ++t) {
    recon[t] = reconstruct_track(ws, setup.tracks[t], roi, setup.shift, q[t], level + base);
  }
  for (int l = h.levels; l >= level; --l) {
    std::vector<const std::vector<double>*> signals;
    for (const auto& r : recon) signals.push_back(&r[at(l - level)]);
    if (signals_checksum(signals) != crcs[at(h.levels - l)]) {
      const stream::ChunkEntry& c = h.chunks[progressive_chunk(h, segment, l)];
      return Status(ErrorCode::kChecksum, "stream offset " + std::to_string(c.offset) +
                                              ": the decoded values of level " + std::to_string(l) + " of segment " +
                                              std::to_string(segment) + " do not match their checksum");
    }
  }
  std::vector<std::vector<double>> out;
  for (auto& r : recon) out.push_back(std::move(r[0]));
  return out;
}

}  // namespace motion::codecs
