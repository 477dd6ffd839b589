// Internal: FKBC's encoder (codecs/fkbc/fkbc_model.h).
#pragma once

#include <vector>

#include "codecs/encoded_stream.h"
#include "codecs/fkbc/fkbc_model.h"
#include "core/encoder_side.h"

namespace motion::codecs {

StepPlan fkbc_step_plan(const Clip& clip, double shell);

// `roi` nodes must be valid node indices and frames within the clip.
// `favour_speed`: every wavelet chunk by coder 1 (progressive/progressive_encoder.h).
StatusOr<EncodedStream> encode_fkbc(const Clip& clip, stream::StreamHeader header, const RoiSpec& roi,
                                    bool fk_compensation, const std::vector<int>* exponents = nullptr,
                                    bool favour_speed = false);

}  // namespace motion::codecs
