// Internal: SPBLF's decoder (codecs/spblf/spblf_encoder.h; docs/format.md, SPBLF).
#pragma once

#include <cstddef>
#include <cstdint>

#include "motion/status.h"
#include "stream/stream_header.h"

namespace motion::codecs {

// Decodes chunk `index` of an SPBLF stream (or of any lossless stream) into
// `rows` (the chunk's frames, stride = channels).
Status decode_spblf_chunk(const stream::StreamHeader& header, std::size_t index, const std::uint8_t* data,
                          std::size_t size, double* rows);

}  // namespace motion::codecs
