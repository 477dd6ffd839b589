#include "motion/transcode.h"

#include "motion/codec.h"

namespace motion {
namespace {

// The options that encode a decoded part of a stream as a stream of its own:
// lossless streams losslessly, others at the stream's step.
EncodeOptions reencode_options(const StreamInfo& info) {
  EncodeOptions o;
  o.codec = info.codec;
  o.mode = info.mode == CodingMode::kLossless ? CodingMode::kLossless : CodingMode::kStep;
  o.step = info.step;
  o.segment = info.segment_frames;
  if (info.codec == CodecId::kIkbp) o.lambda = info.lambda;
  return o;
}

}  // namespace

StatusOr<std::vector<std::uint8_t>> encode_part(const std::uint8_t* stream, std::size_t size, int level, int from,
                                                int to) {
  MOTION_ASSIGN_OR_RETURN(const StreamInfo info, read_stream_info(stream, size));
  if (from == 0 && to == info.frames - 1) {
    if (level == 0) return std::vector<std::uint8_t>(stream, stream + size);
    return preview_stream(stream, size, level);
  }
  MOTION_ASSIGN_OR_RETURN(const Clip part, decode_stream_level(stream, size, level, from, to));
  return encode_clip(part, reencode_options(info));
}

}  // namespace motion
