// Internal: DWT's decoder (codecs/dwt/dwt_model.h).
#pragma once

#include "progressive/progressive_decoder.h"
#include "stream/stream_header.h"

namespace motion::codecs {

StatusOr<ProgressiveCodec> dwt_codec(const stream::StreamHeader& header);

}  // namespace motion::codecs
