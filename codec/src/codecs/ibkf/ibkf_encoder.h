// Internal: IBKF's encoder (codecs/ibkf/ibkf_model.h).
#pragma once

#include <vector>

#include "codecs/encoded_stream.h"
#include "core/encoder_side.h"

namespace motion::codecs {

// Encodes with IBKF. `header` carries mode, step, shell, segment length and
// frame data already; step modes use `exponents` (default: spblf_step_plan's).
StatusOr<EncodedStream> encode_ibkf(const Clip& clip, stream::StreamHeader header,
                                    const std::vector<int>* exponents = nullptr);

}  // namespace motion::codecs
