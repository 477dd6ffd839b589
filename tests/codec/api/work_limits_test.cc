// The caller's work limits (motion/work_limits.h; docs/reliability.md,
// "Resource bounds"): a decode that would hold too many decoded values fails
// before it allocates them, an interrupt hook stops decoding, encoding and
// BVH parsing, and IKBP refuses skeletons whose IK solve would cost too much.
#include "motion/work_limits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "codecs/ikbp/ikbp_model.h"
#include "motion/bvh.h"
#include "motion/codec.h"
#include "motion/synth.h"
#include "test_support.h"

namespace motion {
namespace {

using motion_test::add_end_site;
using motion_test::add_joint;
using motion_test::encode_ok;

const Channel kRot[] = {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};

// A root with `tips` child joints, each with an End Site: every child is an end effector.
Clip wide_clip(int tips, int frames) {
  Skeleton sk;
  add_joint(&sk, "root", -1, 0, 0, 0,
            {Channel::kXposition, Channel::kYposition, Channel::kZposition, Channel::kZrotation, Channel::kXrotation,
             Channel::kYrotation});
  for (int t = 0; t < tips; ++t) {
    const int j = add_joint(&sk, "j" + std::to_string(t), 0, 3 * std::cos(t), 2, 3 * std::sin(t),
                            std::vector<Channel>(std::begin(kRot), std::end(kRot)));
    add_end_site(&sk, j, 0, 1, 0);
  }
  std::vector<std::vector<double>> rows;
  for (int f = 0; f < frames; ++f) {
    std::vector<double> row = {0.5 * f, 90, 0, 0, 0, 0};
    for (int i = 0; i < 3 * tips; ++i) row.push_back(20 * std::sin(0.1 * f + i));
    rows.push_back(row);
  }
  return motion_test::make_clip(sk, rows);
}

EncodeOptions step_options(CodecId codec) {
  EncodeOptions o;
  o.codec = codec;
  o.mode = CodingMode::kStep;
  o.step = 0.5;
  return o;
}

const CodecId kCodecs[] = {CodecId::kSpblf, CodecId::kIkbp, CodecId::kFkbc, CodecId::kIbkf, CodecId::kDwt};

// Counts the polls and says stop from the `stop_after`-th on.
struct StopAfter {
  int stop_after;
  int polls = 0;
  static bool hook(void* self) {
    auto* s = static_cast<StopAfter*>(self);
    return ++s->polls >= s->stop_after;
  }
};

WorkLimits interrupting(StopAfter* s) {
  WorkLimits l;
  l.interrupted = &StopAfter::hook;
  l.context = s;
  return l;
}

TEST(WorkLimits, ADecodeOverTheValueLimitFailsBeforeItStartsAndOneUnderItDecodes) {
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kWalk, 300);
  const std::uint64_t values = clip.values.size();
  for (CodecId codec : kCodecs) {
    SCOPED_TRACE(codec_name(codec));
    EncodeOptions o = step_options(codec);
    o.segment = 32;  // a range decode holds its frames and one segment's
    const std::vector<std::uint8_t> s = encode_ok(clip, o);
    ASSERT_FALSE(s.empty());
    WorkLimits tight;
    tight.max_decoded_values = values / 2;
    tight.limit_source = "the test's limit";
    {
      WorkScope scope(tight);
      StatusOr<Clip> d = decode_stream(s.data(), s.size());
      ASSERT_FALSE(d.ok());
      EXPECT_EQ(d.status().code(), ErrorCode::kLimit);
      EXPECT_NE(d.status().message().find("decoded values at once"), std::string::npos) << d.status().message();
      EXPECT_NE(d.status().message().find("the test's limit"), std::string::npos) << d.status().message();
      StatusOr<std::vector<Eigen::Vector3d>> t = decode_trajectory(s.data(), s.size(), 3, 0, clip.frames - 1);
      ASSERT_FALSE(t.ok());
      EXPECT_EQ(t.status().code(), ErrorCode::kLimit);
      // A range that fits decodes under the same limit.
      EXPECT_TRUE(decode_stream_range(s.data(), s.size(), 0, 9).ok());
    }
    WorkLimits roomy;
    roomy.max_decoded_values = 4 * values;
    WorkScope scope(roomy);
    StatusOr<Clip> d = decode_stream(s.data(), s.size());
    ASSERT_TRUE(d.ok()) << d.status().message();
    EXPECT_EQ(d->values.size(), clip.values.size());
  }
}

TEST(WorkLimits, AnInterruptStopsDecodingOfEveryCodecAndTheScopeEndsWithItsBlock) {
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kDance, 600);
  for (CodecId codec : kCodecs) {
    SCOPED_TRACE(codec_name(codec));
    const std::vector<std::uint8_t> s = encode_ok(clip, step_options(codec));
    ASSERT_FALSE(s.empty());
    StopAfter stop{2};
    const WorkLimits l = interrupting(&stop);
    {
      WorkScope scope(l);
      StatusOr<Clip> d = decode_stream(s.data(), s.size());
      ASSERT_FALSE(d.ok());
      EXPECT_EQ(d.status().code(), ErrorCode::kInterrupted);
      EXPECT_EQ(stop.polls, 2);
    }
    EXPECT_TRUE(decode_stream(s.data(), s.size()).ok());  // no scope: nothing stops it
  }
}

TEST(WorkLimits, AnInterruptStopsEncodingTheMaxErrorSearchAndBvhParsing) {
  const Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 600);
  for (CodecId codec : kCodecs) {
    SCOPED_TRACE(codec_name(codec));
    EncodeOptions o;
    o.codec = codec;  // max-error mode: the search encodes and decodes several times
    StopAfter stop{3};
    const WorkLimits l = interrupting(&stop);
    WorkScope scope(l);
    StatusOr<std::vector<std::uint8_t>> s = encode_clip(clip, o);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.status().code(), ErrorCode::kInterrupted);
  }
  const std::string text = format_bvh(clip);
  StopAfter stop{2};
  const WorkLimits l = interrupting(&stop);
  WorkScope scope(l);
  StatusOr<Clip> parsed = parse_bvh(text);
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.status().code(), ErrorCode::kInterrupted);
}

// The damped least-squares step of a frame costs O(T^3) in its T end
// effectors: a skeleton of 399 of them took 101 s to encode and 11 s to decode
// 20 frames. Up to the limit IKBP encodes; beyond it IKBP refuses at once.
TEST(WorkLimits, IkbpRefusesMoreEndEffectorsThanItsLimitAndEncodesUpToIt) {
  const int cap = static_cast<int>(codecs::kMaxIkbpTips);
  const std::vector<std::uint8_t> at_cap = encode_ok(wide_clip(cap, 10), step_options(CodecId::kIkbp));
  ASSERT_FALSE(at_cap.empty());
  EXPECT_TRUE(decode_stream(at_cap.data(), at_cap.size()).ok());
  for (int tips : {cap + 1, 399}) {
    StatusOr<std::vector<std::uint8_t>> s = encode_clip(wide_clip(tips, 10), step_options(CodecId::kIkbp));
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.status().code(), ErrorCode::kLimit);
    EXPECT_NE(s.status().message().find(std::to_string(tips) + " end effectors"), std::string::npos)
        << s.status().message();
    EXPECT_NE(s.status().message().find("spblf"), std::string::npos) << s.status().message();
    // Lossless IKBP runs no IK: any width encodes.
    EncodeOptions lossless = step_options(CodecId::kIkbp);
    lossless.mode = CodingMode::kLossless;
    EXPECT_TRUE(encode_clip(wide_clip(tips, 10), lossless).ok());
  }
}

// A step-mode stream of 33 end effectors, written before the limit existed
// (tests/data/hostile/MANIFEST): refused with the limit and its offset.
TEST(WorkLimits, IkbpRefusesAStoredStreamBeyondTheLimitNamingTheOffset) {
  const std::filesystem::path p =
      std::filesystem::path(MOTION_SOURCE_DIR) / "tests" / "data" / "hostile" / "ikbp_step_33_tips.mot";
  const std::vector<std::uint8_t> s = motion_test::read_file(p);
  ASSERT_FALSE(s.empty()) << p;
  ASSERT_TRUE(read_stream_info(s.data(), s.size()).ok());
  StatusOr<Clip> d = decode_stream(s.data(), s.size());
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), ErrorCode::kLimit);
  EXPECT_EQ(d.status().message().rfind("stream offset ", 0), 0u) << d.status().message();
  EXPECT_NE(d.status().message().find("33 end effectors"), std::string::npos) << d.status().message();
}

}  // namespace
}  // namespace motion
