#include "wavelet/band_decoder.h"

#include <memory>
#include <string>

#include "core/work_budget.h"
#include "entropy/range_decoder.h"
#include "entropy/residual_decoder.h"
#include "stream/chunk_framing.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

}  // namespace

StatusOr<std::uint32_t> decode_wavelet_chunk(const WaveletSegment& ws, int level,
                                             const std::vector<WaveletTrack>& tracks, const std::uint8_t* data,
                                             std::size_t size, std::uint64_t offset,
                                             std::vector<std::vector<std::int64_t>>* q) {
  if (size < 4)
    return Status(ErrorCode::kTruncated, "stream offset " + std::to_string(offset + size) + ": truncated chunk");
  const std::uint32_t crc = chunk_checksum(data);
  const int b = band_of_chunk(ws, level);
  if (b < 0) return crc;
  entropy::RangeDecoder rc(data + 4, size - 4);
  auto models = std::make_unique<WaveletModels>();
  constexpr std::int64_t kLimit = std::int64_t{1} << 50;  // coefficients are below 2^48, their differences below 2^49
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    int prev = 0;
    MOTION_RETURN_IF_ERROR(core::poll_interrupt(static_cast<std::uint64_t>(ws.band_size[at(b)])));
    std::vector<std::int64_t>& qt = (*q)[t];
    for (int k = 0; k < ws.band_size[at(b)]; ++k) {
      const std::int64_t r = entropy::decode_residual(rc, models->m[tracks[t].klass][prev][parent_class(ws, b, qt, k)]);
      if (r > kLimit || r < -kLimit || rc.overrun()) {
        return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(offset) + ": chunk of level " +
                                               std::to_string(level) + " holds a coefficient out of range");
      }
      const std::size_t i = at(ws.band_start[at(b)] + k);
      qt[i] = b == 0 && k > 0 ? qt[i - 1] + r : r;
      if (qt[i] > kLimit || qt[i] < -kLimit) {
        return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(offset) + ": chunk of level " +
                                               std::to_string(level) + " holds a coefficient out of range");
      }
      prev = entropy::residual_bucket(r);
    }
  }
  return crc;
}

}  // namespace motion::codecs
