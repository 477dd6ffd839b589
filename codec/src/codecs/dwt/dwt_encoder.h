// Internal: DWT's encoder (codecs/dwt/dwt_model.h).
#pragma once

#include <vector>

#include "codecs/encoded_stream.h"
#include "core/encoder_side.h"

namespace motion::codecs {

StepPlan dwt_step_plan(const Clip& clip);
// `favour_speed`: every wavelet chunk by coder 1 (progressive/progressive_encoder.h).
StatusOr<EncodedStream> encode_dwt(const Clip& clip, stream::StreamHeader header,
                                   const std::vector<int>* exponents = nullptr, bool favour_speed = false);

}  // namespace motion::codecs
