// Internal: the encoder of a wavelet chunk (wavelet/band_model.h).
#pragma once

#include <cstdint>
#include <vector>

#include "core/encoder_side.h"
#include "wavelet/band_model.h"

namespace motion::codecs {

// The bytes of chunk `level` (checksum included) from the tracks' coefficients
// and their reconstructions at that level (what reconstruct_track returns for it).
std::vector<std::uint8_t> encode_wavelet_chunk(const WaveletSegment& ws, int level,
                                               const std::vector<WaveletTrack>& tracks,
                                               const std::vector<std::vector<std::int64_t>>& q,
                                               const std::vector<const std::vector<double>*>& signals);

}  // namespace motion::codecs
