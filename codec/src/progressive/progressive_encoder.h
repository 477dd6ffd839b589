// Internal: encoding the progressive structure (progressive/progressive_layout.h).
#pragma once

#include <functional>
#include <vector>

#include "codecs/encoded_stream.h"
#include "core/encoder_side.h"
#include "progressive/progressive_layout.h"

namespace motion::codecs {

// The codec's side of encoding one segment: signal(t) is track t's target over
// the segment's frames; decoded(t, values) receives its full-rate reconstruction.
struct ProgressiveSource {
  std::function<void(int first, int frames)> begin_segment;
  std::function<std::vector<double>(int track)> signal;
  std::function<void(int track, const std::vector<double>& values)> decoded;
};

// Encodes every segment into `out` (chunks and their index entries, in the
// order above). header.levels and header.segment_frames must be set. Each
// chunk is coded by the smaller of coder 0 and coder 1, or by coder 1 when
// `favour_speed` (wavelet/band_encoder.h).
Status encode_progressive(int total_frames, const ProgressiveSetup& setup, stream::StreamHeader& header,
                          ProgressiveSource& source, EncodedStream& out, bool favour_speed = false);

}  // namespace motion::codecs
