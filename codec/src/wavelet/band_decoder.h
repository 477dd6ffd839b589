// Internal: the decoder of a wavelet chunk (wavelet/band_model.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "motion/status.h"
#include "wavelet/band_model.h"

namespace motion::codecs {

// Reads chunk `level`, coded by `coder` (stream::kCoderRange or kCoderRans),
// into the tracks' coefficient arrays (sized ws.frames), returning the
// checksum it stores. `offset` is the chunk's stream offset, for messages.
StatusOr<std::uint32_t> decode_wavelet_chunk(const WaveletSegment& ws, int level,
                                             const std::vector<WaveletTrack>& tracks, const std::uint8_t* data,
                                             std::size_t size, std::uint64_t offset, std::uint8_t coder,
                                             std::vector<std::vector<std::int64_t>>* q);

}  // namespace motion::codecs
