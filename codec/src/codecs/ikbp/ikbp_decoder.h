// Internal: IKBP's decoder (codecs/ikbp/ikbp_encoder.h says what a chunk holds).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "motion/status.h"
#include "stream/stream_header.h"

namespace motion::codecs {

// The tip nodes of a lossy IKBP stream, in tip order (empty for lossless ones).
StatusOr<std::vector<int>> ikbp_tip_nodes(const stream::StreamHeader& header);

// The tip index of `node` in a lossy IKBP stream, or -1 (not a tip, or lossless).
StatusOr<int> ikbp_tip_index(const stream::StreamHeader& header, int node);

// The size of chunk `index`'s head (docs/format.md, 6): its leading bytes up to
// and including the tip stream's CRC, for a lossy stream (has_chunk_heads).
// Checks that CRC.
StatusOr<std::size_t> ikbp_chunk_head_size(const stream::StreamHeader& header, std::size_t index,
                                           const std::uint8_t* data, std::size_t size);

// The decoded positions of every tip over the first `frames` frames of chunk
// `index` ([frame][tip]; all of them when `frames` is at least the chunk's),
// from its head alone (the bytes after it may be absent). Each frame's tips
// depend on the frames before it only, so a read that ends early stops the
// decode there. Checks the head's CRC.
StatusOr<std::vector<std::vector<Eigen::Vector3d>>> decode_ikbp_tips(const stream::StreamHeader& header,
                                                                     std::size_t index, const std::uint8_t* data,
                                                                     std::size_t size, int frames);

Status decode_ikbp_chunk(const stream::StreamHeader& header, std::size_t index, const std::uint8_t* data,
                         std::size_t size, double* rows);

}  // namespace motion::codecs
