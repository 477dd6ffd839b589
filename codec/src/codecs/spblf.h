// Internal: SPBLF, the paper's baseline (and the lossless coder): each channel
// coded on its own by last-frame prediction (channel_coding_shared.h), one
// chunk per segment.
//
// Parameter block: varint channel count C; in step modes, C signed bytes e_c
// giving each channel's step as base_step * 2^(e_c / 4).
#pragma once

#include <cstdint>
#include <vector>

#include "codecs/channel_encoder.h"
#include "motion/skeleton.h"
#include "motion/status.h"
#include "stream/stream_header.h"

namespace motion::codecs {

struct EncodedStream {
  stream::StreamHeader header;
  std::vector<std::vector<std::uint8_t>> chunks;
  SymbolLog log;
};

// Per-channel step exponents from the skeleton's lever arms (docs/codecs.md).
std::vector<int> default_step_exponents(const Skeleton& sk, double shell);

// Encodes with SPBLF. `header` carries mode, step, shell, segment length and
// frame data already; step modes use default_step_exponents.
StatusOr<EncodedStream> encode_spblf(const Clip& clip, stream::StreamHeader header);

// Decodes chunk `index` of an SPBLF stream into `rows` (the chunk's frames, stride = channels).
Status decode_spblf_chunk(const stream::StreamHeader& header, std::size_t index, const std::uint8_t* data,
                          std::size_t size, double* rows);

}  // namespace motion::codecs
