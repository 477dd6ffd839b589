// Internal: what every codec's encoder returns, and the segment loop of the
// codecs with one chunk per segment.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "channels/channel_encoder.h"
#include "core/encoder_side.h"
#include "core/work_budget.h"
#include "motion/status.h"
#include "stream/stream_header.h"

namespace motion::codecs {

struct EncodedStream {
  stream::StreamHeader header;
  std::vector<std::vector<std::uint8_t>> chunks;
  SymbolLog log;
};

// Splits the clip into header.segment_frames-frame segments: for each, adds
// its chunk entry and the bytes `code(first_frame, frames)` returns.
template <typename Code>
Status encode_segments(int total_frames, stream::StreamHeader& header, EncodedStream& out, Code code) {
  const int seg = static_cast<int>(header.segment_frames);
  for (int first = 0; first < total_frames; first += seg) {
    MOTION_RETURN_IF_ERROR(core::poll_interrupt(core::kPollEvery));
    const int frames = total_frames - first < seg ? total_frames - first : seg;
    stream::ChunkEntry entry;
    entry.first_frame = static_cast<std::uint32_t>(first);
    entry.frames = static_cast<std::uint32_t>(frames);
    header.chunks.push_back(entry);
    StatusOr<std::vector<std::uint8_t>> bytes = code(first, frames);
    if (!bytes.ok()) return bytes.status();
    out.chunks.push_back(std::move(bytes).value());
  }
  return Status();
}

// The values whose steps an encoder chooses: each one's default exponent
// (step = base * 2^(e / 4), from the lever arms, docs/codecs.md) and the node
// whose subtree shows its error first.
struct StepPlan {
  std::vector<int> exponents;
  std::vector<int> owners;
};

}  // namespace motion::codecs
