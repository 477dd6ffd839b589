#include "motion/transcode.h"

#include "api/codec_table.h"
#include "motion/codec.h"
#include "transcode/reencode.h"

namespace motion {

StatusOr<std::vector<std::uint8_t>> encode_part(const std::uint8_t* stream, std::size_t size, int level, int from,
                                                int to) {
  MOTION_ASSIGN_OR_RETURN(const StreamInfo info, read_stream_info(stream, size));
  if (from == 0 && to == info.frames - 1) {
    if (level == 0) return std::vector<std::uint8_t>(stream, stream + size);
    return preview_stream(stream, size, level);
  }
  MOTION_ASSIGN_OR_RETURN(const Clip part, decode_stream_level(stream, size, level, from, to));
  return encode_clip(
      part, codecs::reencode_options(info.codec, info.mode, info.step, info.segment_frames, info.levels, info.lambda));
}

}  // namespace motion

namespace motion::codecs {

EncodeOptions reencode_options(CodecId codec, CodingMode mode, double step, int segment, int levels, double lambda) {
  EncodeOptions o;
  o.codec = codec;
  o.mode = mode == CodingMode::kLossless ? CodingMode::kLossless : CodingMode::kStep;
  o.step = step;
  o.segment = segment;
  if (find_codec(codec)->wavelet && o.mode != CodingMode::kLossless) o.levels = levels;
  if (find_codec(codec)->lambda) o.lambda = lambda;
  return o;
}

}  // namespace motion::codecs
