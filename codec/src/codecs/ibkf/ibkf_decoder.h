// Internal: IBKF's decoder (codecs/ibkf/ibkf_model.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "motion/status.h"
#include "stream/stream_header.h"

namespace motion::codecs {

// Decodes chunk `index` of an IBKF stream into `rows` (the chunk's frames, stride = channels).
Status decode_ibkf_chunk(const stream::StreamHeader& header, std::size_t index, const std::uint8_t* data,
                         std::size_t size, double* rows);

// The key frames (segment-relative, ascending) of chunk `index` of a lossy IBKF stream.
StatusOr<std::vector<int>> ibkf_chunk_keys(const stream::StreamHeader& header, std::size_t index,
                                           const std::uint8_t* data, std::size_t size);

}  // namespace motion::codecs
