// Internal: the segment and chunk structure of the progressive codecs (FKBC,
// DWT) over wavelet/band_model.h.
//
// Chunk order in the stream: by quality layer, then by level, coarsest first,
// then by segment: index q x (K + 1) x S + (K - l) x S + s holds layer q of
// level l of segment s (S segments, K levels, Q layers; Q = 1 without a layer
// table). So the bytes a decode at level L and layer q reads are q + 1 runs of
// adjacent chunks; with one layer a prefix of the stream.
//
// Quality layers (docs/format.md 15.3): a coefficient's final integer value v
// is split into layer values d_0 .. d_(Q-1) with v = sum d_j x R_j (R_j the
// header's layer steps, R_(Q-1) = 1): d_0 = round(v / R_0), and each later
// layer codes its rounded share of what is left. A decode at layer q uses
// sum_(j <= q) d_j x R_j: the coefficient at step R_q x the final step.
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

// The chunk index of layer `layer` of level `level` of segment `segment`.
std::size_t progressive_chunk(const stream::StreamHeader& h, int segment, int level, int layer = 0);

// The header's layer steps (R_j above): {1} for a stream without a layer table.
std::vector<std::int64_t> layer_ratios(const stream::StreamHeader& h);

// Splits final coefficients into layer values by `ratios` (above): out[j][t].
std::vector<std::vector<std::vector<std::int64_t>>> split_layers(const std::vector<std::vector<std::int64_t>>& q,
                                                                 const std::vector<std::int64_t>& ratios);

// Adds layer values d x ratio to `sum` (the coefficients of the layers so far).
void add_layer(std::vector<std::vector<std::int64_t>>& sum, const std::vector<std::vector<std::int64_t>>& d,
               std::int64_t ratio);

// Checks that the chunk index has the structure above.
Status check_progressive_index(const stream::StreamHeader& h);

// The stream of the clip at level `level` (< header.levels) and layers 0..`layer`
// of a progressive stream: the header rewritten (its layer table cut to those
// layers and levels), the chunks of levels >= `level` and layers <= `layer`
// copied, the parameter block's geometry replaced (`codec_params` after the
// geometry prefix are kept as they are).
StatusOr<std::vector<std::uint8_t>> progressive_preview(const stream::StreamHeader& h, const std::uint8_t* data,
                                                        std::size_t size, int level, int layer);

}  // namespace motion::codecs
