// Internal: the encoder of a wavelet chunk (wavelet/band_model.h).
#pragma once

#include <cstdint>
#include <vector>

#include "core/encoder_side.h"
#include "stream/chunk_framing.h"
#include "wavelet/band_model.h"

namespace motion::codecs {

// The bytes of chunk `level` (checksum included) from the tracks' coefficients
// and their reconstructions at that level (what reconstruct_track returns for
// it): the smaller of coder 0 and coder 1, or coder 1 when `favour_speed`. A
// chunk that holds no band is coder 0. `earlier`: for a refinement layer
// (band_model.h), per track the coefficients of the layers before it (only
// whether each is non-zero matters); q then holds this layer's values.
CodedChunk encode_wavelet_chunk(const WaveletSegment& ws, int level, const std::vector<WaveletTrack>& tracks,
                                const std::vector<std::vector<std::int64_t>>& q,
                                const std::vector<const std::vector<double>*>& signals, bool favour_speed,
                                const std::vector<std::vector<std::int64_t>>* earlier = nullptr);

}  // namespace motion::codecs
