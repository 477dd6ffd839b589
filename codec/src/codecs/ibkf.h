// Internal: IBKF, the paper's key-frame baseline (METHOD.md 5; docs/codecs.md
// "IBKF"). Per segment, key frames shared by every channel are chosen by
// curve simplification; the decoder rebuilds the other frames by PCHIP
// (codecs/pchip.h) through the decoded key values.
//
// One chunk per segment: the u32 checksum of the segment's decoded values
// (with_checksum), then one range-coder stream: the key-frame gaps, then the
// key values, key by key, as last-key DPCM of Q = round(v / step_c). Zero
// bytes may follow (padding, docs/format.md). Parameter block: SPBLF's
// (channel_params). Lossless IBKF streams are SPBLF lossless under the IBKF id.
#pragma once

#include <cstdint>
#include <vector>

#include "codecs/spblf.h"

namespace motion::codecs {

// The encoder adds key frames until every frame of every channel c is within
// kIbkfTolerance x step_c of the input (rotation channels after unwrapping
// over the segment, so up to a multiple of 360 degrees). Key frames
// themselves are within step_c / 2. 2 by measurement (docs/codecs.md "IBKF").
inline constexpr double kIbkfTolerance = 2.0;

// Encodes with IBKF. `header` carries mode, step, shell, segment length and
// frame data already; step modes use `exponents` (default: spblf_step_plan's).
StatusOr<EncodedStream> encode_ibkf(const Clip& clip, stream::StreamHeader header,
                                    const std::vector<int>* exponents = nullptr);

// Decodes chunk `index` of an IBKF stream into `rows` (the chunk's frames, stride = channels).
Status decode_ibkf_chunk(const stream::StreamHeader& header, std::size_t index, const std::uint8_t* data,
                         std::size_t size, double* rows);

// The key frames (segment-relative, ascending) of chunk `index` of a lossy IBKF stream.
StatusOr<std::vector<int>> ibkf_chunk_keys(const stream::StreamHeader& header, std::size_t index,
                                           const std::uint8_t* data, std::size_t size);

}  // namespace motion::codecs
