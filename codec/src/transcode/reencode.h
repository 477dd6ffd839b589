// Internal: the options that encode a decoded part of a stream as a stream of
// its own (encode_part, and preview_stream of the non-progressive codecs):
// lossless streams losslessly, others at the stream's base step, with its
// segment length, its wavelet levels (progressive streams) and its IK damping
// (codecs that take one): the stream's own parameters, which its header has
// already checked (a segment is a multiple of 2^levels), so they never fail an encode.
#pragma once

#include "motion/codec.h"

namespace motion::codecs {

EncodeOptions reencode_options(CodecId codec, CodingMode mode, double step, int segment, int levels, double lambda);

}  // namespace motion::codecs
