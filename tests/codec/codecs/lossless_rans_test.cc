// Coder 1 for lossless channel chunks (docs/format.md 15.4): exact round
// trips, the encoder's per-chunk choice of the smaller coder, and the
// refusal of crafted tables (sums, sizes, zero-frequency symbols, binary
// decisions with more than two symbols) before any symbol is decoded.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "channels/channel_decoder.h"
#include "channels/channel_model.h"
#include "codecs/spblf/spblf_encoder.h"
#include "motion/codec.h"
#include "motion/synth.h"
#include "stream/byte_writer.h"
#include "stream/chunk_framing.h"
#include "stream/stream_header.h"

namespace motion {
namespace {

using codecs::LosslessCoder;

stream::StreamHeader lossless_header(const Clip& clip, int segment) {
  stream::StreamHeader h;
  h.codec = CodecId::kSpblf;
  h.mode = CodingMode::kLossless;
  h.frames = static_cast<std::uint32_t>(clip.frames);
  h.frame_time = clip.frame_time;
  h.segment_frames = static_cast<std::uint32_t>(segment);
  h.skeleton = clip.skeleton;
  return h;
}

codecs::EncodedStream encode(const Clip& clip, LosslessCoder coder, int segment = 40) {
  StatusOr<codecs::EncodedStream> s = codecs::encode_spblf(clip, lossless_header(clip, segment), nullptr, coder);
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.ok() ? std::move(s).value() : codecs::EncodedStream{};
}

std::vector<std::uint8_t> whole_stream(codecs::EncodedStream e) { return stream::write_stream(e.header, e.chunks); }

// A clip with every kind of lossless decision: relative and fixed scales,
// exceptions (NaN, infinity, a value beyond every scale), -0.
Clip awkward_clip() {
  Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kDance, 90);
  const std::size_t c = static_cast<std::size_t>(clip.channel_count());
  clip.values[5 * c + 4] = std::nan("");
  clip.values[6 * c + 7] = INFINITY;
  clip.values[7 * c + 8] = 1.0e300;
  clip.values[8 * c + 9] = -0.0;
  clip.values[9 * c + 10] = 5.91274e-05;
  return clip;
}

void expect_bit_exact(const Clip& clip, const std::vector<std::uint8_t>& bytes) {
  StatusOr<Clip> back = decode_stream(bytes.data(), bytes.size());
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->values.size(), clip.values.size());
  for (std::size_t i = 0; i < clip.values.size(); ++i) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(back->values[i]), std::bit_cast<std::uint64_t>(clip.values[i])) << i;
  }
}

TEST(LosslessRans, EveryCoderOneChunkDecodesToTheVeryDoubles) {
  for (const Clip& clip : {synth_clip(SynthStyle::kBandai, SynthAction::kWalk, 120), awkward_clip()}) {
    const codecs::EncodedStream e = encode(clip, LosslessCoder::kRans);
    for (const stream::ChunkEntry& c : e.header.chunks) EXPECT_EQ(c.coder, stream::kCoderRans);
    const std::vector<std::uint8_t> bytes = whole_stream(e);
    EXPECT_EQ(bytes[4], 2);  // coder-1 chunks make the stream version 2
    expect_bit_exact(clip, bytes);
  }
}

TEST(LosslessRans, TheDefaultKeepsTheSmallerCoderOfEachChunk) {
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kDance, 200);
  const codecs::EncodedStream range = encode(clip, LosslessCoder::kRange);
  const codecs::EncodedStream rans = encode(clip, LosslessCoder::kRans);
  const codecs::EncodedStream smaller = encode(clip, LosslessCoder::kSmaller);
  ASSERT_EQ(smaller.chunks.size(), range.chunks.size());
  for (std::size_t i = 0; i < smaller.chunks.size(); ++i) {
    const bool one = rans.chunks[i].size() < range.chunks[i].size();
    EXPECT_EQ(smaller.header.chunks[i].coder, one ? stream::kCoderRans : stream::kCoderRange) << i;
    EXPECT_EQ(smaller.chunks[i], one ? rans.chunks[i] : range.chunks[i]) << i;
  }
  expect_bit_exact(clip, whole_stream(smaller));
}

// Decodes `coded` (a coder-1 data block) as a lossless chunk of `clip`'s skeleton.
Status decode_crafted(const Clip& clip, const std::vector<std::uint8_t>& coded, int frames) {
  codecs::ChannelSetup setup;
  codecs::describe_channels(clip.skeleton, &setup);
  const std::vector<std::uint8_t> chunk = codecs::with_checksum(0, coded);
  std::vector<double> rows(static_cast<std::size_t>(frames) * static_cast<std::size_t>(setup.channels()));
  return codecs::decode_channel_segment(setup, chunk.data(), chunk.size(), 100, frames, setup.channels(), rows.data(),
                                        stream::kCoderRans);
}

// A coder-1 data block: one table for `context` given as raw varints, no raw
// bits, no words, every state at 2^16.
std::vector<std::uint8_t> one_table(int context, const std::vector<std::uint64_t>& table) {
  stream::ByteWriter w;
  w.varint(1);
  w.varint(static_cast<std::uint64_t>(context));
  for (std::uint64_t v : table) w.varint(v);
  w.varint(0);  // raw bytes
  w.varint(0);  // words
  for (int i = 0; i < 4; ++i) w.u32(1u << 16);
  return w.take();
}

void expect_refused(const std::vector<std::uint8_t>& coded, const std::string& what) {
  const Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 4);
  const Status s = decode_crafted(clip, coded, 4);
  ASSERT_FALSE(s.ok()) << what;
  EXPECT_EQ(s.code(), ErrorCode::kCorrupt) << s.message();
  EXPECT_NE(s.message().find(what), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("stream offset 1"), std::string::npos) << s.message();
}

TEST(LosslessRans, ACraftedTableIsRefusedBeforeUse) {
  // Context 12: the first value context, a residual (63 symbols at most).
  expect_refused(one_table(12, {2, 4000, 95}), "frequencies sum to 4095, not 4096");
  expect_refused(one_table(12, {2, 4096, 1}), "frequencies sum to 4097, not 4096");
  expect_refused(one_table(12, {64, 4096}), "symbol count 64 is outside 1..63");
  expect_refused(one_table(12, {0}), "symbol count 0 is outside 1..63");
  expect_refused(one_table(12, {2, 4097, 1}), "frequency 4097 exceeds 4096");
  expect_refused(one_table(12, {3, 4096, 0, 0}), "a zero-frequency run reaches symbol 2");
  // Binary decisions (plan mode, plan order, negative zero) have two symbols at most.
  for (int binary : {0, 2, 3, 4, 6, 7, 8}) {
    expect_refused(one_table(binary, {3, 4094, 1, 1}), "symbol count 3 is outside 1..2");
  }
  expect_refused(one_table(21, {1, 4096}), "which the codec does not use (it has 21)");
}

TEST(LosslessRans, AChunkWithoutTheTablesItNeedsIsRefused) {
  // A valid table for the plan scale only: the first plan's mode has no table.
  expect_refused(one_table(1, {1, 4096}), "a symbol in a context the chunk has no table for");
}

TEST(LosslessRans, EveryChangedByteOfACoderOneChunkIsAnError) {
  const Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 24);
  const codecs::EncodedStream e = encode(clip, LosslessCoder::kRans, 24);
  ASSERT_EQ(e.chunks.size(), 1u);
  const std::vector<std::uint8_t>& chunk = e.chunks[0];
  codecs::ChannelSetup setup;
  codecs::describe_channels(clip.skeleton, &setup);
  std::vector<double> rows(static_cast<std::size_t>(clip.frames) * static_cast<std::size_t>(setup.channels()));
  ASSERT_TRUE(codecs::decode_channel_segment(setup, chunk.data(), chunk.size(), 0, clip.frames, setup.channels(),
                                             rows.data(), stream::kCoderRans)
                  .ok());
  for (std::size_t i = 0; i < chunk.size(); ++i) {
    std::vector<std::uint8_t> bad = chunk;
    bad[i] ^= 0x10;
    const Status s = codecs::decode_channel_segment(setup, bad.data(), bad.size(), 0, clip.frames, setup.channels(),
                                                    rows.data(), stream::kCoderRans);
    EXPECT_FALSE(s.ok()) << "byte " << i << " of " << chunk.size();
  }
}

}  // namespace
}  // namespace motion
