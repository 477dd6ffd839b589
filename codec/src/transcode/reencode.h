// Internal: the options that encode a decoded part of a stream as a stream of
// its own (encode_part, and preview_stream of the non-progressive codecs):
// lossless streams losslessly, others at the stream's base step, with its
// segment length (and IK damping, for codecs that take one).
#pragma once

#include "motion/codec.h"

namespace motion::codecs {

EncodeOptions reencode_options(CodecId codec, CodingMode mode, double step, int segment, double lambda);

}  // namespace motion::codecs
