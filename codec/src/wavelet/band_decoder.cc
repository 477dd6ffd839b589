#include "wavelet/band_decoder.h"

#include <memory>
#include <optional>
#include <string>

#include "core/work_budget.h"
#include "entropy/range_decoder.h"
#include "entropy/rans_decoder.h"
#include "entropy/residual_decoder.h"
#include "stream/chunk_framing.h"
#include "stream/stream_header.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

Status out_of_range(std::uint64_t offset, int level) {
  return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(offset) + ": chunk of level " +
                                         std::to_string(level) + " holds a coefficient out of range");
}

// Decodes band b's residuals in coding order: next(track, k, prev_bucket)
// returns one residual, or nullopt once the coder failed.
template <typename Next>
Status decode_band(const WaveletSegment& ws, int b, int level, const std::vector<WaveletTrack>& tracks,
                   std::uint64_t offset, std::vector<std::vector<std::int64_t>>* q, bool refinement, std::int64_t limit,
                   Next next) {
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    int prev = 0;
    MOTION_RETURN_IF_ERROR(core::poll_interrupt(static_cast<std::uint64_t>(ws.band_size[at(b)])));
    std::vector<std::int64_t>& qt = (*q)[t];
    for (int k = 0; k < ws.band_size[at(b)]; ++k) {
      const std::optional<std::int64_t> r = next(t, k, prev);
      if (!r || *r > limit || *r < -limit) return out_of_range(offset, level);
      const std::size_t i = at(ws.band_start[at(b)] + k);
      qt[i] = b == 0 && k > 0 && !refinement ? qt[i - 1] + *r : *r;
      if (qt[i] > limit || qt[i] < -limit) return out_of_range(offset, level);
      prev = entropy::residual_bucket(*r);
    }
  }
  return Status();
}

}  // namespace

StatusOr<std::uint32_t> decode_wavelet_chunk(const WaveletSegment& ws, int level,
                                             const std::vector<WaveletTrack>& tracks, const std::uint8_t* data,
                                             std::size_t size, std::uint64_t offset, std::uint8_t coder,
                                             std::vector<std::vector<std::int64_t>>* q,
                                             const std::vector<std::vector<std::int64_t>>* earlier,
                                             std::int64_t limit) {
  if (size < 4)
    return Status(ErrorCode::kTruncated, "stream offset " + std::to_string(offset + size) + ": truncated chunk");
  const std::uint32_t crc = chunk_checksum(data);
  const int b = band_of_chunk(ws, level);
  if (b < 0) return crc;
  const auto earlier_of = [&](std::size_t t) { return earlier ? &(*earlier)[t] : nullptr; };
  if (coder == stream::kCoderRans) {
    entropy::RansDecoder rans;
    MOTION_RETURN_IF_ERROR(rans.open(data + 4, size - 4, static_cast<std::size_t>(offset) + 4, kWaveletRansContexts));
    const Status s = decode_band(ws, b, level, tracks, offset, q, earlier != nullptr, limit,
                                 [&](std::size_t t, int k, int prev) -> std::optional<std::int64_t> {
                                   const std::int64_t r = rans.decode(
                                       wavelet_chunk_rans_context(ws, b, tracks[t].klass, earlier_of(t), k, prev));
                                   if (rans.failed()) return std::nullopt;
                                   return r;
                                 });
    if (!s.ok() && !rans.failed()) return s;
    MOTION_RETURN_IF_ERROR(rans.finish());  // the coder's own reason when it failed
    return crc;
  }
  entropy::RangeDecoder rc(data + 4, size - 4);
  auto models = std::make_unique<WaveletModels>();
  MOTION_RETURN_IF_ERROR(decode_band(ws, b, level, tracks, offset, q, earlier != nullptr, limit,
                                     [&](std::size_t t, int k, int prev) -> std::optional<std::int64_t> {
                                       const auto [first, second] =
                                           wavelet_range_model(ws, b, (*q)[t], earlier_of(t), k, prev);
                                       const std::int64_t r =
                                           entropy::decode_residual(rc, models->m[tracks[t].klass][first][second]);
                                       if (rc.overrun()) return std::nullopt;
                                       return r;
                                     }));
  return crc;
}

}  // namespace motion::codecs
