// Internal: FKBC's decoder (codecs/fkbc/fkbc_model.h).
#pragma once

#include "progressive/progressive_decoder.h"
#include "stream/stream_header.h"

namespace motion::codecs {

StatusOr<ProgressiveCodec> fkbc_codec(const stream::StreamHeader& header);

}  // namespace motion::codecs
