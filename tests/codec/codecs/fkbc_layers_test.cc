// Quality layers of the progressive codecs (docs/format.md 15.3): a layered
// stream decodes at full quality to the single-layer stream's values, a decode
// at (level L, layer q) reads exactly the chunks of levels >= L and layers <= q,
// each layer refines the one before, and the header's error table says what
// each (level, layer) decode is off by.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "motion/codec.h"
#include "motion/metrics.h"
#include "motion/synth.h"
#include "stream/stream_header.h"
#include "stream_rewrite.h"

namespace motion {
namespace {

const Clip& walk() {
  static const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kWalk, 300);
  return clip;
}

std::vector<std::uint8_t> encode(const Clip& clip, EncodeOptions o) {
  StatusOr<std::vector<std::uint8_t>> s = encode_clip(clip, o);
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.ok() ? *s : std::vector<std::uint8_t>();
}

EncodeOptions step_options(CodecId codec, int layers, std::vector<int> steps = {}) {
  EncodeOptions o;
  o.codec = codec;
  o.mode = CodingMode::kStep;
  o.step = 0.2;
  o.segment = 128;
  o.layers = layers;
  o.layer_steps = std::move(steps);
  return o;
}

Clip decode_at(const std::vector<std::uint8_t>& s, int level, int layer) {
  StatusOr<StreamInfo> info = read_stream_info(s.data(), s.size());
  EXPECT_TRUE(info.ok());
  StatusOr<Clip> c = decode_stream_level(s.data(), s.size(), level, 0, info->frames - 1, layer);
  EXPECT_TRUE(c.ok()) << c.status().message();
  return c.ok() ? *c : Clip();
}

TEST(QualityLayers, FullQualityDecodesToTheSingleLayerValues) {
  for (CodecId codec : {CodecId::kFkbc, CodecId::kDwt}) {
    const std::vector<std::uint8_t> one = encode(walk(), step_options(codec, 1));
    const std::vector<std::uint8_t> three = encode(walk(), step_options(codec, 3, {16, 4, 1}));
    ASSERT_EQ(one[4], 1);    // one layer: no version-2 feature
    ASSERT_EQ(three[4], 2);  // layers: version 2
    for (int level : {0, 2, 4}) {
      EXPECT_EQ(decode_at(one, level, kFullQuality).values, decode_at(three, level, kFullQuality).values);
      EXPECT_EQ(decode_at(three, level, 2).values, decode_at(three, level, 99).values);  // beyond the last: full
    }
  }
}

TEST(QualityLayers, EachLayerRefinesTheOneBefore) {
  const std::vector<std::uint8_t> s = encode(walk(), step_options(CodecId::kFkbc, 3, {64, 8, 1}));
  double previous = 1e300;
  for (int layer = 0; layer < 3; ++layer) {
    StatusOr<ErrorReport> e = compare_clips(walk(), decode_at(s, 0, layer));
    ASSERT_TRUE(e.ok());
    EXPECT_LT(e->max_position_error, previous) << "layer " << layer;
    previous = e->max_position_error;
  }
}

TEST(QualityLayers, ADecodeReadsExactlyTheChunksOfItsLevelsAndLayers) {
  const std::vector<std::uint8_t> s = encode(walk(), step_options(CodecId::kFkbc, 3, {16, 4, 1}));
  StatusOr<StreamInfo> info = read_stream_info(s.data(), s.size());
  ASSERT_TRUE(info.ok());
  ASSERT_EQ(info->layers, 3);
  for (int level = 0; level <= info->levels; ++level) {
    for (int layer = 0; layer < 3; ++layer) {
      const std::vector<int> needed = needed_chunks(*info, level, 0, info->frames - 1, layer);
      std::vector<int> expected;
      for (std::size_t i = 0; i < info->chunks.size(); ++i) {
        if (info->chunks[i].level >= level && info->chunks[i].layer <= layer) expected.push_back(static_cast<int>(i));
      }
      EXPECT_EQ(needed, expected);
      // The chunks left out may hold anything: the decode is the same without them.
      std::vector<std::uint8_t> holes = s;
      for (std::size_t i = 0; i < info->chunks.size(); ++i) {
        if (std::find(needed.begin(), needed.end(), static_cast<int>(i)) != needed.end()) continue;
        std::fill_n(holes.begin() + static_cast<std::ptrdiff_t>(info->chunks[i].offset), info->chunks[i].size, 0xA5);
      }
      EXPECT_EQ(decode_at(s, level, layer).values, decode_at(holes, level, layer).values)
          << "level " << level << " layer " << layer;
      EXPECT_EQ(info->layer_bytes[static_cast<std::size_t>(level)][static_cast<std::size_t>(layer)], [&] {
        std::size_t bytes = info->header_bytes;
        for (int i : needed) bytes += info->chunks[static_cast<std::size_t>(i)].size;
        return bytes;
      }());
    }
  }
  // Layer-major order: every layer-0 chunk comes before every layer-1 chunk.
  for (std::size_t i = 1; i < info->chunks.size(); ++i) EXPECT_LE(info->chunks[i - 1].layer, info->chunks[i].layer);
}

TEST(QualityLayers, APreviewAtALayerDecodesAsTheLayerDecode) {
  const std::vector<std::uint8_t> s = encode(walk(), step_options(CodecId::kFkbc, 3, {16, 4, 1}));
  for (int level : {0, 3}) {
    for (int layer : {0, 1}) {
      StatusOr<std::vector<std::uint8_t>> p = preview_stream(s.data(), s.size(), level, layer);
      ASSERT_TRUE(p.ok()) << p.status().message();
      StatusOr<Clip> c = decode_stream(p->data(), p->size());
      ASSERT_TRUE(c.ok()) << c.status().message();
      EXPECT_EQ(c->values, decode_at(s, level, layer).values) << "level " << level << " layer " << layer;
      StatusOr<StreamInfo> pi = read_stream_info(p->data(), p->size());
      ASSERT_TRUE(pi.ok());
      EXPECT_EQ(pi->layers, layer + 1);
    }
  }
}

TEST(QualityLayers, ANegativeLayerIsRefusedNamingIt) {
  const std::vector<std::uint8_t> s = encode(walk(), step_options(CodecId::kFkbc, 2, {8, 1}));
  StatusOr<Clip> c = decode_stream_level(s.data(), s.size(), 1, 0, 99, -1);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), ErrorCode::kInvalidArgument);
  EXPECT_NE(c.status().message().find("layer -1"), std::string::npos) << c.status().message();
  StatusOr<std::vector<std::uint8_t>> p = preview_stream(s.data(), s.size(), 1, -2);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find("layer -2"), std::string::npos) << p.status().message();
}

TEST(QualityLayers, TheMaxErrorBoundHoldsAtFullQualityAndTheTableSaysSo) {
  EncodeOptions o = step_options(CodecId::kFkbc, 3);  // the default layer steps
  o.mode = CodingMode::kMaxError;
  o.max_error = 0.5;
  const std::vector<std::uint8_t> s = encode(walk(), o);
  StatusOr<StreamInfo> info = read_stream_info(s.data(), s.size());
  ASSERT_TRUE(info.ok());
  ASSERT_EQ(info->layers, 3);
  StatusOr<ErrorReport> full = compare_clips(walk(), decode_at(s, 0, kFullQuality), info->shell);
  ASSERT_TRUE(full.ok());
  EXPECT_LE(std::max(full->max_position_error, full->max_shell_error), 0.5);
  ASSERT_EQ(info->layer_max_error.size(), static_cast<std::size_t>(info->levels + 1));
  // The table's full-quality, full-rate cell is the measured maximum (rounded up to a float).
  const double cell = info->layer_max_error[0][2];
  EXPECT_GE(cell, std::max(full->max_position_error, full->max_shell_error));
  EXPECT_LE(cell, 0.5 * (1 + 1e-6));
  // Coarser layers are off by more.
  EXPECT_GT(info->layer_max_error[0][0], cell);
  EXPECT_GT(info->layer_mean_error[0][0], info->layer_mean_error[0][2]);
}

TEST(QualityLayers, LayerOptionsAreChecked) {
  EncodeOptions o = step_options(CodecId::kFkbc, 3, {8, 2});
  StatusOr<std::vector<std::uint8_t>> s = encode_clip(walk(), o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("\"layer_steps\" must give one step per layer"), std::string::npos)
      << s.status().message();
  o.layer_steps = {8, 8, 1};
  s = encode_clip(walk(), o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("must decrease"), std::string::npos) << s.status().message();
  o.layer_steps = {8, 4, 2};
  s = encode_clip(walk(), o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("must end with 1"), std::string::npos) << s.status().message();
  o = step_options(CodecId::kIkbp, 2);
  s = encode_clip(walk(), o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("\"layers\" and \"layer_steps\" apply to the lossy"), std::string::npos)
      << s.status().message();
}

std::string refusal(const std::vector<std::uint8_t>& s) {
  StatusOr<Clip> c = decode_stream(s.data(), s.size());
  return c.ok() ? "accepted" : c.status().message();
}

TEST(QualityLayers, BadLayerKeysAreRefusedWithTheirOffsets) {
  const std::vector<std::uint8_t> s = encode(walk(), step_options(CodecId::kFkbc, 3, {16, 4, 1}));
  // A layer beyond the header's count.
  const std::string beyond =
      refusal(motion_test::rewrite_stream(s, [](stream::StreamHeader& h, auto&) { h.chunks[0].layer = 5; }));
  EXPECT_NE(beyond.find("chunk 0: layer 5 is beyond the stream's 3 layers"), std::string::npos) << beyond;
  // A missing layer: the header says 3, the chunks of layer 2 are gone.
  const std::string missing = refusal(motion_test::rewrite_stream(s, [](stream::StreamHeader& h, auto& chunks) {
    while (!h.chunks.empty() && h.chunks.back().layer == 2) {
      h.chunks.pop_back();
      chunks.pop_back();
    }
    h.layer_steps = {16, 4, 1};
  }));
  EXPECT_NE(missing.find("the chunks of level 0, layer 2 cover frames 0..0"), std::string::npos) << missing;
  // Layers out of order: layer 1's chunks before layer 0's (each layer still covers the frames).
  const std::string swapped = refusal(motion_test::rewrite_stream(s, [](stream::StreamHeader& h, auto& chunks) {
    std::size_t first1 = 0;
    while (h.chunks[first1].layer == 0) ++first1;
    std::size_t end1 = first1;
    while (h.chunks[end1].layer == 1) ++end1;
    std::rotate(h.chunks.begin(), h.chunks.begin() + static_cast<std::ptrdiff_t>(first1),
                h.chunks.begin() + static_cast<std::ptrdiff_t>(end1));
    std::rotate(chunks.begin(), chunks.begin() + static_cast<std::ptrdiff_t>(first1),
                chunks.begin() + static_cast<std::ptrdiff_t>(end1));
  }));
  EXPECT_NE(swapped.find("chunk 0 is not level 4, layer 0 of segment 0"), std::string::npos) << swapped;
  EXPECT_EQ(swapped.rfind("stream offset ", 0), 0u) << swapped;
  // A layer table on a stream that is not progressive.
  EncodeOptions lossless;
  lossless.codec = CodecId::kFkbc;
  lossless.mode = CodingMode::kLossless;
  const std::string table =
      refusal(motion_test::rewrite_stream(encode(walk(), lossless), [](stream::StreamHeader& h, auto&) {
        h.version = 2;
        h.layer_steps = {4, 1};
      }));
  EXPECT_NE(table.find("stream offset 6: quality layers are used only by lossy FKBC and DWT streams"),
            std::string::npos)
      << table;
}

}  // namespace
}  // namespace motion
