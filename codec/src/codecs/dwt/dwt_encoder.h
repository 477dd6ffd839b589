// Internal: DWT's encoder (codecs/dwt/dwt_model.h).
#pragma once

#include <vector>

#include "codecs/encoded_stream.h"
#include "core/encoder_side.h"

namespace motion::codecs {

StepPlan dwt_step_plan(const Clip& clip);
StatusOr<EncodedStream> encode_dwt(const Clip& clip, stream::StreamHeader header,
                                   const std::vector<int>* exponents = nullptr);

}  // namespace motion::codecs
