// Internal: IKBP's encoder. The IKBP codec (ikbp_model.h, ikbp_loop.h): one chunk per segment, each a
// u32 CRC-32C of the segment's decoded converted values, then the range coder
// data of the closed loop: the chunk's head (the tip stream and its own
// CRC-32C, all a trajectory of a tip reads), then the main stream. Lossless
// IKBP streams are coded as SPBLF lossless (the channel coder), under the IKBP
// codec id.
//
// Parameter block (lossy): the angle layout and the per-track step exponents
// (write_ikbp_params); version-2 streams: revision 2's (write_ikbp_params_v2).
#pragma once

#include <vector>

#include "codecs/encoded_stream.h"
#include "codecs/ikbp/ikbp_settings.h"
#include "core/encoder_side.h"

namespace motion::codecs {

// One exponent per IKBP track (ikbp_model.h; version-2 headers: ikbp_model_v2.h), owners as StepPlan says.
StepPlan ikbp_step_plan(const Clip& clip, const stream::StreamHeader& header);

// A version-2 header codes with revision 2 and `settings`' weights.
StatusOr<EncodedStream> encode_ikbp(const Clip& clip, stream::StreamHeader header, const IkbpSettings& settings,
                                    const std::vector<int>* exponents = nullptr);

}  // namespace motion::codecs
