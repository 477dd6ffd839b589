// Internal: decodes one segment of channel values (see channel_model.h).
#pragma once

#include <cstdint>

#include "channels/channel_model.h"
#include "motion/status.h"

namespace motion::codecs {

// Decodes `frames` rows into `rows` (row stride `stride`; the setup's channels
// are the first ones). `base` is the chunk's offset in the stream, for
// messages; `coder` the chunk's coder id (stream::kCoderRans: a lossless
// chunk of docs/format.md 15.4). Fails with kCorrupt or kTruncated naming the
// offset.
Status decode_channel_segment(const ChannelSetup& setup, const std::uint8_t* data, std::size_t size, std::size_t base,
                              int frames, int stride, double* rows, std::uint8_t coder = 0);

}  // namespace motion::codecs
