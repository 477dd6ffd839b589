// Internal: SPBLF, the paper's baseline (and the lossless coder): each channel
// coded on its own by last-frame prediction (channel_coding_shared.h), one
// chunk per segment.
//
// Parameter block: varint channel count C; in step modes, C signed bytes e_c
// giving each channel's step as base_step * 2^(e_c / 4).
#pragma once

#include <cstdint>
#include <string>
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

// Splits the clip into header.segment_frames-frame segments: for each, adds
// its chunk entry and the bytes `code(first_frame, frames)` returns.
template <typename Code>
Status encode_segments(int total_frames, stream::StreamHeader& header, EncodedStream& out, Code code) {
  const int seg = static_cast<int>(header.segment_frames);
  for (int first = 0; first < total_frames; first += seg) {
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

// The parameter block above: channel count, and the step exponents in step modes.
std::vector<std::uint8_t> channel_params(CodingMode mode, int channels, const std::vector<int>& exponents);
// The channel setup a parameter block describes (steps in step modes);
// kCorrupt messages start with `codec` (e.g. "SPBLF").
StatusOr<ChannelSetup> channel_setup_from_params(const stream::StreamHeader& h, const std::string& codec);

// One exponent per channel.
StepPlan spblf_step_plan(const Skeleton& sk, double shell);

// Codes one segment: (setup, rows, frames, row stride, log) -> chunk bytes.
using SegmentCoder = StatusOr<std::vector<std::uint8_t>> (*)(const ChannelSetup&, const double*, int, int, SymbolLog*);

// A codec with SPBLF's parameter block and one chunk per segment, each from
// `code`; `codec` names it in messages. Exponents as encode_spblf's.
StatusOr<EncodedStream> encode_channel_codec(const Clip& clip, stream::StreamHeader header, const std::vector<int>* exponents,
                                             const std::string& codec, SegmentCoder code);

// Encodes with SPBLF. `header` carries mode, step, shell, segment length and
// frame data already; step modes use `exponents` (default: spblf_step_plan's).
StatusOr<EncodedStream> encode_spblf(const Clip& clip, stream::StreamHeader header,
                                     const std::vector<int>* exponents = nullptr);

// Decodes chunk `index` of an SPBLF stream into `rows` (the chunk's frames, stride = channels).
Status decode_spblf_chunk(const stream::StreamHeader& header, std::size_t index, const std::uint8_t* data,
                          std::size_t size, double* rows);

}  // namespace motion::codecs
