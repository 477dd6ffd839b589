// The levels a stream offers to level decodes and previews
// (max_preview_level; docs/format.md 13, "Level L").
#include <gtest/gtest.h>

#include <vector>

#include "motion/codec.h"
#include "motion/synth.h"

namespace motion {
namespace {

std::vector<std::uint8_t> encode_wavelet(CodecId codec, int levels) {
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kWalk, 40);
  EncodeOptions o;
  o.codec = codec;
  o.mode = CodingMode::kStep;
  o.step = 0.5;
  o.levels = levels;
  StatusOr<std::vector<std::uint8_t>> s = encode_clip(clip, o);
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.ok() ? *s : std::vector<std::uint8_t>();
}

// A progressive stream of K = 0 levels offers level 0 only: a level-1 decode or
// preview of it is refused (it crashed before: the offered levels were those of
// a non-progressive stream, and the decoder reconstructed below level K).
TEST(PreviewLevels, ProgressiveStreamsWithoutLevelsOfferOnlyLevelZero) {
  for (CodecId codec : {CodecId::kFkbc, CodecId::kDwt}) {
    const std::vector<std::uint8_t> s = encode_wavelet(codec, 0);
    ASSERT_FALSE(s.empty());
    StatusOr<StreamInfo> info = read_stream_info(s.data(), s.size());
    ASSERT_TRUE(info.ok());
    ASSERT_EQ(info->mode, CodingMode::kStep);
    ASSERT_EQ(info->levels, 0);
    EXPECT_EQ(max_preview_level(*info), 0);
    EXPECT_TRUE(decode_stream_level(s.data(), s.size(), 0, 0, info->frames - 1).ok());
    StatusOr<Clip> one = decode_stream_level(s.data(), s.size(), 1, 0, info->frames - 1);
    ASSERT_FALSE(one.ok());
    EXPECT_EQ(one.status().code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(one.status().message().find("levels 0..0"), std::string::npos) << one.status().message();
    StatusOr<std::vector<std::uint8_t>> preview = preview_stream(s.data(), s.size(), 1);
    ASSERT_FALSE(preview.ok());
    EXPECT_EQ(preview.status().code(), ErrorCode::kInvalidArgument);
  }
}

// With K levels, levels 0..K are offered and K + 1 is refused.
TEST(PreviewLevels, ProgressiveStreamsOfferTheirLevels) {
  const std::vector<std::uint8_t> s = encode_wavelet(CodecId::kFkbc, 2);
  StatusOr<StreamInfo> info = read_stream_info(s.data(), s.size());
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(max_preview_level(*info), 2);
  EXPECT_TRUE(decode_stream_level(s.data(), s.size(), 2, 0, info->frames - 1).ok());
  EXPECT_FALSE(decode_stream_level(s.data(), s.size(), 3, 0, info->frames - 1).ok());
}

}  // namespace
}  // namespace motion
