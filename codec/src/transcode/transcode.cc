#include "motion/transcode.h"

#include "api/codec_table.h"
#include "codecs/ikbp/ikbp_model_v2.h"
#include "motion/codec.h"
#include "transcode/reencode.h"

namespace motion {

StatusOr<std::vector<std::uint8_t>> encode_part(const std::uint8_t* stream, std::size_t size, int level, int from,
                                                int to, int layer) {
  MOTION_ASSIGN_OR_RETURN(const stream::StreamHeader h, stream::parse_stream_header(stream, size));
  if (from == 0 && to == static_cast<int>(h.frames) - 1) {
    // Every layer (a negative one is preview_stream's to refuse).
    if (level == 0 && layer >= static_cast<int>(h.layers) - 1) return std::vector<std::uint8_t>(stream, stream + size);
    return preview_stream(stream, size, level, layer);
  }
  MOTION_ASSIGN_OR_RETURN(const Clip part, decode_stream_level(stream, size, level, from, to, layer));
  return encode_clip(part, codecs::reencode_options(h));
}

}  // namespace motion

namespace motion::codecs {

EncodeOptions reencode_options(const stream::StreamHeader& h) {
  EncodeOptions o;
  o.codec = h.codec;
  o.mode = h.mode;
  if (h.mode == CodingMode::kStep) o.step = h.step;
  if (h.mode == CodingMode::kMaxError) {
    o.max_error = h.max_error;
    o.shell = h.shell;
  }
  o.segment = static_cast<int>(h.segment_frames);
  if (find_codec(h.codec)->wavelet && h.mode != CodingMode::kLossless) o.levels = h.levels;
  if (find_codec(h.codec)->lambda) o.lambda = h.lambda;
  // A lossy IKBP stream of version 2 re-encodes with its revision and weights.
  IkbpParams p;
  if (h.codec == CodecId::kIkbp && h.version >= 2 && h.mode != CodingMode::kLossless &&
      read_ikbp_params_any(h, &p).ok()) {
    o.ikbp_revision = 2;
    o.ik_velocity = p.settings.velocity_weight;
    o.ik_tip_velocity = p.settings.tip_velocity_weight;
  }
  return o;
}

}  // namespace motion::codecs
