// Internal: the segment and chunk structure of the progressive codecs (FKBC,
// DWT) over wavelet/band_model.h.
//
// Chunk order in the stream: by level, coarsest first, then by segment:
// index (K - l) x S + s holds level l of segment s (S segments, K levels). So
// the bytes a decode at level L reads are a prefix of the stream: the header
// and the first (K - L + 1) x S chunks.
//
// Encoding runs track after track over each segment: the codec gives each
// track's signal (it may depend on the tracks decoded before: FKBC's
// forward-kinematics compensation) and receives its full-rate reconstruction.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "motion/status.h"
#include "stream/byte_reader.h"
#include "stream/byte_writer.h"
#include "stream/stream_header.h"
#include "wavelet/band_model.h"

namespace motion::codecs {

// The transform's geometry. A stream made by an encoder has base 0 and the
// header's frames and segment length. A preview at level B (preview_stream)
// keeps the chunks of levels >= B of the stream it came from, renumbered
// l - B: its geometry says so (base B, the original frames and segment
// length), so its decoder computes with the original segments (band gains,
// supports) exactly as the original's decoder does at level l + B.
struct Geometry {
  int base = 0;
  std::uint32_t frames = 0;
  std::uint32_t segment_frames = 0;
};

// The geometry prefix of a progressive codec's parameter block: varint base,
// frames, segment length.
void write_geometry(stream::ByteWriter& w, const Geometry& g);
// Reads and checks it against the header.
Status read_geometry(const stream::StreamHeader& h, stream::ByteReader& r, Geometry* g);

struct ProgressiveSetup {
  Geometry geometry;
  std::vector<WaveletTrack> tracks;
  std::vector<std::pair<int, int>> roi_frames;  // frames of the original clip, inclusive
  int shift = 0;
};

// Segment-local parts of the ROI frame ranges.
std::vector<std::pair<int, int>> local_roi(const std::vector<std::pair<int, int>>& frames, int first, int count);

// The chunk index of level `level` of segment `segment`.
std::size_t progressive_chunk(const stream::StreamHeader& h, int segment, int level);

// Checks that the chunk index has the structure above.
Status check_progressive_index(const stream::StreamHeader& h);

// The stream of the clip at level `level` (< header.levels) of a progressive
// stream: the header rewritten, the chunks of levels >= `level` copied, the
// parameter block's geometry replaced (`codec_params` after the geometry
// prefix are kept as they are).
StatusOr<std::vector<std::uint8_t>> progressive_preview(const stream::StreamHeader& h, const std::uint8_t* data,
                                                        std::size_t size, int level);

}  // namespace motion::codecs
