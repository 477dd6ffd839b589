// Internal: codes one segment of channel values (see channel_model.h).
#pragma once

#include <cstdint>
#include <vector>

#include "channels/channel_model.h"
#include "core/encoder_side.h"
#include "motion/status.h"
#include "stream/chunk_framing.h"

namespace motion::codecs {

// The residual symbols coded, by class (for the zeroth-order entropy measure).
struct SymbolLog {
  static constexpr int kStreams = 8;
  std::vector<std::int64_t> by_class[kStreams];
};

// Codes `frames` rows starting at `rows` (each row `stride` doubles; the
// setup's channels are the first ones): lossless chunks by the coder
// setup.lossless_coder asks for, step chunks by coder 0. Fails with
// kInvalidArgument when a value cannot be quantised at its step.
StatusOr<CodedChunk> encode_channel_segment(const ChannelSetup& setup, const double* rows, int frames, int stride,
                                            SymbolLog* log);

}  // namespace motion::codecs
