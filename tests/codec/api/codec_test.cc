// The codecs through the public API: lossless exactness, the max-error
// guarantee (joints, End Sites and virtual points), range decoding, and bad
// streams failing with errors that name an offset.
#include "motion/codec.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "bound_checks.h"
#include "motion/bvh.h"
#include "motion/kinematics.h"
#include "motion/metrics.h"
#include "motion/synth.h"
#include "test_support.h"

namespace motion {
namespace {

bool bit_identical(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

std::vector<std::uint8_t> encode_or_die(const Clip& clip, const EncodeOptions& o, EncodeReport* r = nullptr) {
  StatusOr<std::vector<std::uint8_t>> s = encode_clip(clip, o, r);
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.ok() ? *s : std::vector<std::uint8_t>();
}

EncodeOptions lossless(CodecId codec = CodecId::kSpblf) {
  EncodeOptions o;
  o.codec = codec;
  o.mode = CodingMode::kLossless;
  return o;
}

TEST(Lossless, BuiltinClipsDecodeToTheSameDoubles) {
  for (const SynthClip& s : builtin_clips()) {
    std::vector<std::uint8_t> bytes = encode_or_die(s.clip, lossless());
    StatusOr<Clip> back = decode_stream(bytes.data(), bytes.size());
    ASSERT_TRUE(back.ok()) << back.status().message();
    EXPECT_TRUE(bit_identical(back->values, s.clip.values)) << s.name;
    EXPECT_TRUE(back->skeleton.same_as(s.clip.skeleton)) << s.name;
    EXPECT_EQ(back->position_rule, s.clip.position_rule);
    EXPECT_EQ(back->frame_time, s.clip.frame_time);
  }
}

TEST(Lossless, SpecialValuesSurvive) {
  Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 40);
  const std::vector<double> special = {
      -0.0, 0.0, 5e-324, -1e-310, 1.7976931348623157e308, 0.1, 1.0 / 3.0, 123456789012345678.0, -2.5e-7, 1e22, 1e23};
  for (std::size_t i = 0; i < special.size(); ++i) clip.values[i * 7 + 3] = special[i];
  std::vector<std::uint8_t> bytes = encode_or_die(clip, lossless());
  StatusOr<Clip> back = decode_stream(bytes.data(), bytes.size());
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_TRUE(bit_identical(back->values, clip.values));
}

TEST(Lossless, EveryCorpusClipIsBitExactAndItsBvhReparsesIdentically) {
  MOTION_REQUIRE_CORPUS();
  const std::vector<std::string> files = motion_test::corpus_files();
  for (std::size_t i = 0; i < files.size(); i += motion_test::corpus_stride()) {
    const std::string& path = files[i];
    StatusOr<Clip> clip = read_bvh_file(path);
    ASSERT_TRUE(clip.ok()) << clip.status().message();
    std::vector<std::uint8_t> bytes = encode_or_die(*clip, lossless());
    StatusOr<Clip> back = decode_stream(bytes.data(), bytes.size());
    ASSERT_TRUE(back.ok()) << path << ": " << back.status().message();
    ASSERT_TRUE(bit_identical(back->values, clip->values)) << path;
    StatusOr<Clip> reparsed = parse_bvh(format_bvh(*back), path);
    ASSERT_TRUE(reparsed.ok()) << reparsed.status().message();
    ASSERT_TRUE(bit_identical(reparsed->values, clip->values)) << path;
  }
}

EncodeOptions spblf_max_error(double e) {
  EncodeOptions o;
  o.codec = CodecId::kSpblf;
  o.mode = CodingMode::kMaxError;
  o.max_error = e;
  return o;
}

TEST(MaxError, BoundHoldsOnJointsEndSitesAndVirtualPoints) {
  for (const SynthClip& s : builtin_clips()) {
    for (double e : {1.0, 0.1, 0.01}) {
      std::vector<std::uint8_t> bytes = encode_or_die(s.clip, spblf_max_error(e));
      motion_test::expect_within_bound(s.clip, bytes, CodecId::kSpblf, e, motion_test::documented_shell(s.clip), false,
                                       s.name + " E=" + std::to_string(e));
    }
  }
}

TEST(MaxError, CorpusSampleHoldsTheBound) {
  MOTION_REQUIRE_CORPUS();
  const std::string dir = motion_test::corpus_dir();
  for (const char* name : {"/cmu/01_01.bvh", "/bandai1/dataset-1_walk_normal_001.bvh", "/exporters/mocapbank.bvh"}) {
    StatusOr<Clip> clip = read_bvh_file(dir + name);
    ASSERT_TRUE(clip.ok());
    std::vector<std::uint8_t> bytes = encode_or_die(*clip, spblf_max_error(0.1));
    motion_test::expect_within_bound(*clip, bytes, CodecId::kSpblf, 0.1, motion_test::documented_shell(*clip), false,
                                     name);
  }
}

// A bound that quantising cannot reach (a huge shell, a tiny bound) gives the
// lossless stream, which holds any bound, with every codec: the search ends
// where the codec cannot code the clip at its step (FKBC failed there instead).
TEST(MaxError, BeyondWhatQuantisingReachesEveryCodecKeepsTheLosslessStream) {
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kKick, 64);
  for (CodecId codec : {CodecId::kIkbp, CodecId::kFkbc, CodecId::kSpblf, CodecId::kIbkf, CodecId::kDwt}) {
    for (const auto& [max_error, shell] : {std::pair{0.0, 1e300}, std::pair{1e-300, -1.0}}) {
      EncodeOptions o;
      o.codec = codec;
      o.max_error = max_error;
      o.shell = shell;
      SCOPED_TRACE(std::string(codec_name(codec)) + " max_error " + std::to_string(max_error));
      const std::vector<std::uint8_t> bytes = encode_or_die(clip, o);
      StatusOr<StreamInfo> info = read_stream_info(bytes.data(), bytes.size());
      ASSERT_TRUE(info.ok()) << info.status().message();
      EXPECT_EQ(info->mode, CodingMode::kLossless);
      StatusOr<Clip> back = decode_stream(bytes.data(), bytes.size());
      ASSERT_TRUE(back.ok());
      EXPECT_TRUE(bit_identical(back->values, clip.values));
    }
  }
}

// In step mode a step too fine for the clip's values is refused, with its own code, by every codec.
TEST(Step, AStepTooFineForTheValuesIsRefused) {
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kKick, 64);
  for (CodecId codec : {CodecId::kIkbp, CodecId::kFkbc, CodecId::kSpblf, CodecId::kIbkf, CodecId::kDwt}) {
    EncodeOptions o;
    o.codec = codec;
    o.mode = CodingMode::kStep;
    o.step = 1e-20;
    StatusOr<std::vector<std::uint8_t>> s = encode_clip(clip, o);
    ASSERT_FALSE(s.ok()) << codec_name(codec);
    EXPECT_EQ(s.status().code(), ErrorCode::kStepTooFine) << codec_name(codec) << ": " << s.status().message();
    EXPECT_NE(s.status().message().find("the step is too fine for this clip"), std::string::npos)
        << s.status().message();
  }
}

// Every channel within half its step, each channel's step from the documented
// lever-arm rule (bound_checks.h), not from the planner; and each channel
// uses its half step (a finer step than documented would not).
TEST(Step, QuantisationErrorIsHalfAStepPerChannel) {
  // Every channel moves (a few degrees or units of deterministic noise), so
  // that each one's quantisation error shows its step.
  Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kKick, 100);
  for (std::size_t i = 0; i < clip.values.size(); ++i) clip.values[i] += 3.0 * std::sin(0.7 * static_cast<double>(i));
  EncodeOptions o;
  o.codec = CodecId::kSpblf;
  o.mode = CodingMode::kStep;
  o.step = 0.05;
  std::vector<std::uint8_t> bytes = encode_or_die(clip, o);
  StatusOr<StreamInfo> info = read_stream_info(bytes.data(), bytes.size());
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info->mode, CodingMode::kStep);
  StatusOr<Clip> back = decode_stream(bytes.data(), bytes.size());
  ASSERT_TRUE(back.ok());
  const std::vector<int> e = motion_test::documented_step_exponents(clip.skeleton);
  for (int c = 0; c < clip.channel_count(); ++c) {
    const double step = o.step * std::exp2(e[static_cast<std::size_t>(c)] / 4.0);
    double worst = 0;
    for (int f = 0; f < clip.frames; ++f) {
      const double d = motion_test::channel_difference(clip.skeleton, c, back->frame(f)[c], clip.frame(f)[c]);
      worst = std::max(worst, std::fabs(d) / step);
    }
    EXPECT_LE(worst, 0.5 + 1e-9) << "channel " << c << " (e = " << e[static_cast<std::size_t>(c)] << ")";
    EXPECT_GE(worst, 0.45) << "channel " << c << " (e = " << e[static_cast<std::size_t>(c)]
                           << "): finer than its documented step";
  }
}

TEST(Range, EqualsTheSliceOfAWholeDecodeAndReadsOnlyCoveringSegments) {
  Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kDance, 300);
  EncodeOptions o = lossless();
  o.segment = 50;
  std::vector<std::uint8_t> bytes = encode_or_die(clip, o);
  StatusOr<Clip> range = decode_stream_range(bytes.data(), bytes.size(), 120, 179);
  ASSERT_TRUE(range.ok()) << range.status().message();
  ASSERT_EQ(range->frames, 60);
  const std::size_t c = static_cast<std::size_t>(clip.channel_count());
  EXPECT_EQ(0, std::memcmp(range->values.data(), clip.values.data() + 120 * c, 60 * c * sizeof(double)));
  // Corrupting a segment outside the range does not affect it; inside, it is detected.
  StatusOr<StreamInfo> info = read_stream_info(bytes.data(), bytes.size());
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info->segments, 6);
  std::vector<std::uint8_t> damaged = bytes;
  damaged[info->header_bytes + 5] ^= 0x40;  // inside segment 0
  EXPECT_TRUE(decode_stream_range(damaged.data(), damaged.size(), 120, 179).ok());
  StatusOr<Clip> bad = decode_stream_range(damaged.data(), damaged.size(), 0, 10);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), ErrorCode::kChecksum);
  EXPECT_NE(bad.status().message().find("stream offset"), std::string::npos);
}

TEST(Level, NonProgressiveLevelKeepsEveryFrameMultipleOfTheStride) {
  Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 101);
  EncodeOptions o = lossless();
  o.segment = 40;
  std::vector<std::uint8_t> bytes = encode_or_die(clip, o);
  StatusOr<StreamInfo> info = read_stream_info(bytes.data(), bytes.size());
  ASSERT_TRUE(info.ok());
  ASSERT_EQ(info->chunks.size(), 3u);
  ASSERT_EQ(info->level_bytes.size(), 1u);
  EXPECT_EQ(info->level_bytes[0], bytes.size());
  EXPECT_EQ(needed_chunks(*info, 0, 45, 85), (std::vector<int>{1, 2}));
  StatusOr<Clip> lv = decode_stream_level(bytes.data(), bytes.size(), 2, 3, 100);
  ASSERT_TRUE(lv.ok()) << lv.status().message();
  ASSERT_EQ(lv->frames, 25);  // frames 4, 8, ..., 100
  EXPECT_DOUBLE_EQ(lv->frame_time, clip.frame_time * 4);
  const std::size_t c = static_cast<std::size_t>(clip.channel_count());
  EXPECT_EQ(0, std::memcmp(lv->frame(0), clip.frame(4), c * sizeof(double)));
  EXPECT_EQ(0, std::memcmp(lv->frame(24), clip.frame(100), c * sizeof(double)));
  EXPECT_FALSE(decode_stream_level(bytes.data(), bytes.size(), 2, 5, 7).ok());
  EXPECT_FALSE(decode_stream_level(bytes.data(), bytes.size(), 7, 0, 100).ok());
  StatusOr<std::vector<std::uint8_t>> pv = preview_stream(bytes.data(), bytes.size(), 1);
  ASSERT_TRUE(pv.ok()) << pv.status().message();
  StatusOr<Clip> back = decode_stream(pv->data(), pv->size());
  ASSERT_TRUE(back.ok());
  ASSERT_EQ(back->frames, 51);
  EXPECT_EQ(0, std::memcmp(back->frame(50), clip.frame(100), c * sizeof(double)));
}

TEST(BadStreams, TruncationAndBitFlipsFailWithAnOffset) {
  Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 60);
  std::vector<std::uint8_t> bytes = encode_or_die(clip, lossless());
  for (std::size_t n = 0; n < bytes.size(); n += 1 + n / 16) {
    StatusOr<Clip> r = decode_stream(bytes.data(), n);
    ASSERT_FALSE(r.ok()) << "a stream cut to " << n << " bytes decoded";
  }
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::vector<std::uint8_t> b = bytes;
    b[i] ^= static_cast<std::uint8_t>(1u << (i % 8));
    StatusOr<Clip> r = decode_stream(b.data(), b.size());
    ASSERT_FALSE(r.ok()) << "a flip at byte " << i << " went unnoticed";
    EXPECT_FALSE(r.status().message().empty());
  }
  const std::uint8_t junk[] = {'B', 'V', 'H', '!', 0, 0, 0, 0, 0, 0, 0, 0};
  StatusOr<Clip> r = decode_stream(junk, sizeof junk);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kBadMagic);
  EXPECT_EQ(r.status().message(), "stream offset 0: not a motion value (bad magic)");
}

TEST(Determinism, EncodingTwiceGivesTheSameBytes) {
  Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kKick, 66);
  for (CodingMode mode : {CodingMode::kLossless, CodingMode::kStep, CodingMode::kMaxError}) {
    EncodeOptions o;
    o.codec = CodecId::kSpblf;
    o.mode = mode;
    o.step = 0.1;
    o.max_error = 0.1;
    EXPECT_EQ(encode_or_die(clip, o), encode_or_die(clip, o));
  }
}

}  // namespace
}  // namespace motion
