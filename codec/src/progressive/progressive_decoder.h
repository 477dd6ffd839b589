// Internal: decoding the progressive structure (progressive/progressive_layout.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "progressive/progressive_layout.h"

namespace motion::codecs {

// What a decoder needs of a progressive codec's stream (lossy FKBC or DWT): the tracks and how
// their signals become channel rows.
struct ProgressiveCodec {
  ProgressiveSetup setup;
  // signals: one per track at some level, `frames` samples each -> frames x channels rows.
  std::function<Status(const std::vector<std::vector<double>>& signals, int frames, double* rows)> to_rows;
};
// The layer a decode asked for at `layer` reads up to: the stream's last
// when `layer` is beyond it.
int last_layer_read(const stream::StreamHeader& h, int layer);

// Decodes segment `segment` at level `level` and quality layer `layer` (beyond
// the last: the last): `chunk(l, q)` gives the bytes of level l's chunk of layer
// q, checked against the index, for l = K..level, q = 0..layer. Returns each
// track's signal at that level (ceil(frames / 2^level) samples), checked
// against the checksums of every chunk read.
StatusOr<std::vector<std::vector<double>>> decode_progressive_segment(
    const stream::StreamHeader& h, const ProgressiveSetup& setup, int segment, int level, int layer,
    const std::function<StatusOr<std::pair<const std::uint8_t*, std::size_t>>(int level, int layer)>& chunk);

}  // namespace motion::codecs
