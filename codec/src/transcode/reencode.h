// Internal: the options that encode a decoded part of a stream as a stream of
// its own (encode_part, and preview_stream of the non-progressive codecs):
// lossless streams losslessly; max-error streams in max-error mode at the
// stream's bound and shell, so that the new stream is within the bound of the
// decoded part it codes (a re-encode at the stream's step, with the codec's
// default step plan rather than the one the search tuned, was up to ten times
// the bound away: docs/sql.md, "What agrees with what"); step streams at the
// stream's base step. The segment length and wavelet levels are the stream's
// (and the IK damping, for codecs that take one): its header has checked them
// (a segment is a multiple of 2^levels), so they never fail an encode.
#pragma once

#include "motion/codec.h"
#include "stream/stream_header.h"

namespace motion::codecs {

EncodeOptions reencode_options(const stream::StreamHeader& h);

}  // namespace motion::codecs
