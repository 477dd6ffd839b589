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
// `earlier`: a refinement layer's (band_model.h), per track the coefficients
// of the layers before it; `limit`: the largest magnitude a value of this layer
// may have (a layer's values are multiplied by its step ratio).
StatusOr<std::uint32_t> decode_wavelet_chunk(const WaveletSegment& ws, int level,
                                             const std::vector<WaveletTrack>& tracks, const std::uint8_t* data,
                                             std::size_t size, std::uint64_t offset, std::uint8_t coder,
                                             std::vector<std::vector<std::int64_t>>* q,
                                             const std::vector<std::vector<std::int64_t>>* earlier = nullptr,
                                             std::int64_t limit = kWaveletCoefficientLimit);

}  // namespace motion::codecs
