// Internal: SPBLF's encoder. SPBLF is the paper's baseline (and the lossless
// coder of every codec): each channel coded on its own by last-frame
// prediction (channels/), one chunk per segment, the parameter block of
// channels/channel_params.h.
#pragma once

#include <string>
#include <vector>

#include "channels/channel_model.h"
#include "codecs/encoded_stream.h"
#include "core/encoder_side.h"
#include "motion/skeleton.h"

namespace motion::codecs {

// One exponent per channel.
StepPlan spblf_step_plan(const Skeleton& sk, double shell);

// Codes one segment: (setup, rows, frames, row stride, log) -> chunk bytes.
using SegmentCoder = StatusOr<CodedChunk> (*)(const ChannelSetup&, const double*, int, int, SymbolLog*);

// A codec with SPBLF's parameter block and one chunk per segment, each from
// `code`; `codec` names it in messages. Exponents as encode_spblf's.
StatusOr<EncodedStream> encode_channel_codec(const Clip& clip, stream::StreamHeader header,
                                             const std::vector<int>* exponents, const std::string& codec,
                                             SegmentCoder code, LosslessCoder lossless = LosslessCoder::kRange);

// Encodes with SPBLF. `header` carries mode, step, shell, segment length and
// frame data already; step modes use `exponents` (default: spblf_step_plan's);
// lossless chunks the coder `lossless` asks for.
StatusOr<EncodedStream> encode_spblf(const Clip& clip, stream::StreamHeader header,
                                     const std::vector<int>* exponents = nullptr,
                                     LosslessCoder lossless = LosslessCoder::kRange);

}  // namespace motion::codecs
