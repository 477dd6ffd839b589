// Internal: what every codec's encoder returns, and the segment loop of the
// codecs with one chunk per segment.
#pragma once

#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "channels/channel_encoder.h"
#include "core/encoder_side.h"
#include "core/work_budget.h"
#include "motion/status.h"
#include "stream/chunk_framing.h"
#include "stream/stream_header.h"

namespace motion::codecs {

struct EncodedStream {
  stream::StreamHeader header;
  std::vector<std::vector<std::uint8_t>> chunks;
  SymbolLog log;
};

// Pads a chunk with zero bytes (which its decoder never reads) to the size the
// reader's limit wants for its frames (docs/format.md 4: frames x max(1,
// channels) <= 728 x size + 65536): a chunk of static motion codes more values
// per byte than the limit allows.
inline void pad_for_reader(std::vector<std::uint8_t>* chunk, int frames, int channels) {
  const std::uint64_t need =
      static_cast<std::uint64_t>(frames) * static_cast<std::uint64_t>(channels > 1 ? channels : 1);
  if (need <= 65536) return;
  const std::size_t min_size = static_cast<std::size_t>((need - 65536 + 727) / 728);
  if (chunk->size() < min_size) chunk->resize(min_size, 0);
}

// Splits the clip into header.segment_frames-frame segments: for each, adds
// its chunk entry and the bytes `code(first_frame, frames)` returns (a
// CodedChunk also gives the entry its coder).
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
    auto bytes = code(first, frames);
    if (!bytes.ok()) return bytes.status();
    if constexpr (std::is_same_v<std::decay_t<decltype(*bytes)>, CodedChunk>) {
      header.chunks.back().coder = bytes->coder;
      out.chunks.push_back(std::move(bytes->bytes));
    } else {
      out.chunks.push_back(std::move(bytes).value());
    }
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
