// The chunk index is checked before anything is allocated from it: chunks
// cover the frames once and in order, and no chunk claims more values than its
// bytes can carry. Streams rebuilt with valid checksums reach these checks.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bound_checks.h"
#include "motion/bvh.h"
#include "motion/codec.h"
#include "motion/synth.h"
#include "stream/stream_header.h"
#include "stream_rewrite.h"

namespace motion {
namespace {

std::vector<std::uint8_t> lossless_stream(const Clip& clip, int segment) {
  EncodeOptions o;
  o.codec = CodecId::kSpblf;
  o.mode = CodingMode::kLossless;
  o.segment = segment;
  StatusOr<std::vector<std::uint8_t>> s = encode_clip(clip, o);
  EXPECT_TRUE(s.ok());
  return s.ok() ? *s : std::vector<std::uint8_t>();
}

// SPBLF in step mode: coder 0 only, so version 1.
std::vector<std::uint8_t> step_stream(const Clip& clip, int segment) {
  EncodeOptions o;
  o.codec = CodecId::kSpblf;
  o.mode = CodingMode::kStep;
  o.step = 0.1;
  o.segment = segment;
  StatusOr<std::vector<std::uint8_t>> s = encode_clip(clip, o);
  EXPECT_TRUE(s.ok());
  return s.ok() ? *s : std::vector<std::uint8_t>();
}

// Re-serialises a stream after `edit` changes its header, with fresh checksums.
template <typename Edit>
std::vector<std::uint8_t> rewrite(const std::vector<std::uint8_t>& bytes, Edit edit) {
  return motion_test::rewrite_stream(bytes, [&](stream::StreamHeader& h, auto&) { edit(h); });
}

TEST(FormatVersion, AnEncodeWithoutVersion2FeaturesWritesVersion1) {
  const std::vector<std::uint8_t> bytes = step_stream(synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 30), 20);
  ASSERT_GT(bytes.size(), 4u);
  EXPECT_EQ(bytes[4], 1);
  StatusOr<stream::StreamHeader> h = stream::parse_stream_header(bytes.data(), bytes.size());
  ASSERT_TRUE(h.ok()) << h.status().message();
  EXPECT_EQ(h->version, 1);
}

TEST(FormatVersion, TheHeaderKeepsItsVersionThroughAWriteAndAParse) {
  const std::vector<std::uint8_t> bytes = lossless_stream(synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 30), 20);
  const std::vector<std::uint8_t> v2 = rewrite(bytes, [](stream::StreamHeader& h) { h.version = 2; });
  ASSERT_GT(v2.size(), 4u);
  EXPECT_EQ(v2[4], 2);
  StatusOr<stream::StreamHeader> h = stream::parse_stream_header(v2.data(), v2.size());
  ASSERT_TRUE(h.ok()) << h.status().message();
  EXPECT_EQ(h->version, 2);
}

TEST(FormatVersion, AVersionAboveTheReadersIsRefusedWithItsOffset) {
  const std::vector<std::uint8_t> bytes = lossless_stream(synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 30), 20);
  for (std::uint8_t v : {std::uint8_t{0}, std::uint8_t{3}, std::uint8_t{255}}) {
    const std::vector<std::uint8_t> bad = rewrite(bytes, [v](stream::StreamHeader& h) { h.version = v; });
    StatusOr<Clip> r = decode_stream(bad.data(), bad.size());
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), ErrorCode::kBadVersion);
    EXPECT_NE(r.status().message().find("stream offset 4: format version " + std::to_string(v)), std::string::npos)
        << r.status().message();
  }
}

// Version 2's chunk key (docs/format.md 15.1): the refusals name the key's offset.
::testing::AssertionResult refused_at_key(const std::vector<std::uint8_t>& bad, const std::string& what) {
  StatusOr<stream::StreamHeader> h = stream::parse_stream_header(bad.data(), bad.size());
  if (h.ok()) return ::testing::AssertionFailure() << "accepted";
  if (h.status().code() != ErrorCode::kCorrupt) return ::testing::AssertionFailure() << h.status().message();
  const std::string& m = h.status().message();
  if (m.rfind("stream offset ", 0) != 0 || m.find(what) == std::string::npos) return ::testing::AssertionFailure() << m;
  return ::testing::AssertionSuccess();
}

TEST(ChunkKey, AVersion2IndexRoundTripsItsKeys) {
  const std::vector<std::uint8_t> bytes = lossless_stream(synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 60), 20);
  const std::vector<std::uint8_t> v2 = rewrite(bytes, [](stream::StreamHeader& h) { h.version = 2; });
  EXPECT_EQ(v2.size(), bytes.size() + 3);  // one key byte per chunk
  StatusOr<Clip> a = decode_stream(bytes.data(), bytes.size());
  StatusOr<Clip> b = decode_stream(v2.data(), v2.size());
  ASSERT_TRUE(a.ok() && b.ok()) << b.status().message();
  EXPECT_EQ(a->values, b->values);
}

TEST(ChunkKey, ALayerBeyondTheHeadersCountIsRefused) {
  const std::vector<std::uint8_t> bytes = lossless_stream(synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 60), 20);
  const std::vector<std::uint8_t> bad = rewrite(bytes, [](stream::StreamHeader& h) { h.chunks[1].layer = 3; });
  EXPECT_EQ(bad[4], 2);
  EXPECT_TRUE(refused_at_key(bad, "chunk 1: layer 3 is beyond the stream's 1 layer"));
}

TEST(ChunkKey, AnUnknownCoderIdIsRefused) {
  const std::vector<std::uint8_t> bytes = lossless_stream(synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 60), 20);
  for (std::uint8_t coder : {std::uint8_t{2}, std::uint8_t{15}}) {
    const std::vector<std::uint8_t> bad =
        rewrite(bytes, [coder](stream::StreamHeader& h) { h.chunks[2].coder = coder; });
    EXPECT_TRUE(refused_at_key(bad, "chunk 2: unknown coder id " + std::to_string(coder)));
  }
}

TEST(ChunkKey, CoderOneOnAChunkThatHasNoRansFormIsRefused) {
  // A step-mode SPBLF chunk has no coder-1 form (lossless and wavelet chunks have, docs/format.md 15.1).
  const std::vector<std::uint8_t> bytes = step_stream(synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 60), 20);
  const std::vector<std::uint8_t> bad = rewrite(bytes, [](stream::StreamHeader& h) { h.chunks[0].coder = 1; });
  EXPECT_TRUE(refused_at_key(bad, "chunk 0: coder 1 (rANS) is used only by"));
}

TEST(StreamIndex, OverlappingChunksAreRefused) {
  const std::vector<std::uint8_t> bytes = lossless_stream(synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 60), 20);
  const std::vector<std::uint8_t> bad = rewrite(bytes, [](stream::StreamHeader& h) { h.chunks[1].first_frame = 0; });
  StatusOr<Clip> r = decode_stream(bad.data(), bad.size());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kCorrupt);
  EXPECT_NE(r.status().message().find("starts at frame 0, expected 20"), std::string::npos) << r.status().message();
}

TEST(StreamIndex, AHugeFrameClaimIsRefusedBeforeAllocating) {
  const std::vector<std::uint8_t> bytes = lossless_stream(synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 60), 240);
  const std::vector<std::uint8_t> bad = rewrite(bytes, [](stream::StreamHeader& h) {
    h.frames = 0x7FFFFFFF;
    h.chunks[0].frames = 0x7FFFFFFF;
  });
  StatusOr<Clip> r = decode_stream(bad.data(), bad.size());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kCorrupt);
  EXPECT_NE(r.status().message().find("more than its"), std::string::npos) << r.status().message();
}

TEST(StreamIndex, MissingFramesAreRefused) {
  const std::vector<std::uint8_t> bytes = lossless_stream(synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 60), 20);
  const std::vector<std::uint8_t> bad = rewrite(bytes, [](stream::StreamHeader& h) { h.frames = 61; });
  StatusOr<Clip> r = decode_stream(bad.data(), bad.size());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kCorrupt);
}

TEST(Limits, ValuesTooLargeForTheStepFailToEncodeRatherThanDecode) {
  Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 4);
  clip.values[0] = -3e14;
  clip.values[static_cast<std::size_t>(clip.channel_count())] = 3e14;
  EncodeOptions o;
  o.codec = CodecId::kSpblf;
  o.mode = CodingMode::kStep;
  o.step = 0.1;
  StatusOr<std::vector<std::uint8_t>> s = encode_clip(clip, o);
  if (!s.ok()) {
    EXPECT_EQ(s.status().code(), ErrorCode::kStepTooFine) << s.status().message();
    return;
  }
  // A stream it did write must decode to the values, each within half its
  // documented step (plus the rounding of a double of that size).
  StatusOr<Clip> back = decode_stream(s->data(), s->size());
  ASSERT_TRUE(back.ok()) << "the encoder wrote a stream its decoder refuses: " << back.status().message();
  ASSERT_EQ(back->values.size(), clip.values.size());
  const std::vector<int> e = motion_test::documented_step_exponents(clip.skeleton);
  for (int f = 0; f < clip.frames; ++f) {
    for (int c = 0; c < clip.channel_count(); ++c) {
      const double v = clip.frame(f)[c];
      const double step = o.step * std::exp2(e[static_cast<std::size_t>(c)] / 4.0);
      const double d = motion_test::channel_difference(clip.skeleton, c, back->frame(f)[c], v);
      EXPECT_LE(std::fabs(d), step / 2 + 4 * std::fabs(v) * 0x1p-52) << "frame " << f << " channel " << c;
    }
  }
}

TEST(Limits, JointNamesLongerThanStreamsStoreAreRefusedByTheReader) {
  const std::string name(5000, 'a');
  const std::string bvh = "HIERARCHY\nROOT " + name +
                          "\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0\n";
  StatusOr<Clip> c = parse_bvh(bvh, "long.bvh");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), ErrorCode::kLimit);
  EXPECT_EQ(c.status().message().rfind("long.bvh:2:6: ", 0), 0u) << c.status().message();
}

TEST(Limits, IkbpRefusesJointsWithMoreThanThreeRotationChannels) {
  const std::string bvh =
      "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 4 Zrotation Xrotation Zrotation Yrotation\n JOINT b\n {\n  "
      "OFFSET 0 1 0\n"
      "  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n}\nMOTION\nFrames: 2\n"
      "Frame Time: 0.1\n1 2 3 4 5 6 7\n1 2 3 4 5 6 7\n";
  StatusOr<Clip> c = parse_bvh(bvh, "four.bvh");
  ASSERT_TRUE(c.ok()) << c.status().message();
  EncodeOptions o;
  o.codec = CodecId::kIkbp;
  o.mode = CodingMode::kStep;
  o.step = 0.1;
  StatusOr<std::vector<std::uint8_t>> s = encode_clip(*c, o);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), ErrorCode::kUnsupported);
  o.codec = CodecId::kSpblf;
  EXPECT_TRUE(encode_clip(*c, o).ok());
}

}  // namespace
}  // namespace motion
