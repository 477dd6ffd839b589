// encode_part (motion/transcode.h): a part of a stream encoded as a stream of
// its own keeps the source's coding parameters (codec, mode, step or bound,
// segment length, wavelet levels, IK damping), whatever they are.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <tuple>
#include <vector>

#include "motion/codec.h"
#include "motion/metrics.h"
#include "motion/synth.h"
#include "motion/transcode.h"
#include "stream/stream_header.h"
#include "test_support.h"

namespace motion {
namespace {

struct Source {
  CodecId codec;
  CodingMode mode;
  int segment;
  int levels;  // -1: the default
};

// Issue 19, finding 5: progressive streams whose levels are not the default
// (a segment of 8 with 2 levels fails a re-encode at 4; a 1-level stream came back with 4).
const Source kSources[] = {
    {CodecId::kDwt, CodingMode::kStep, 8, 2},       {CodecId::kDwt, CodingMode::kStep, 4, 1},
    {CodecId::kDwt, CodingMode::kStep, 16, 0},      {CodecId::kFkbc, CodingMode::kStep, 8, 3},
    {CodecId::kFkbc, CodingMode::kMaxError, 32, 5}, {CodecId::kFkbc, CodingMode::kStep, 0, -1},
    {CodecId::kIkbp, CodingMode::kStep, 10, -1},    {CodecId::kSpblf, CodingMode::kLossless, 12, -1},
    {CodecId::kDwt, CodingMode::kLossless, 8, -1},
};

std::string describe(const StreamInfo& i) {
  return std::string(codec_name(i.codec)) + " " + mode_name(i.mode) + " step " + std::to_string(i.step) + " segment " +
         std::to_string(i.segment_frames) + " levels " + std::to_string(i.levels) + " lambda " +
         std::to_string(i.lambda);
}

TEST(EncodePart, KeepsTheSourcesCodingParameters) {
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kKick, 40);
  for (const Source& src : kSources) {
    EncodeOptions o;
    o.codec = src.codec;
    o.mode = src.mode;
    if (src.mode == CodingMode::kStep) o.step = 0.5;
    o.segment = src.segment;
    o.levels = src.levels;
    const std::vector<std::uint8_t> stream = motion_test::encode_ok(clip, o);
    ASSERT_FALSE(stream.empty());
    StatusOr<StreamInfo> info = read_stream_info(stream.data(), stream.size());
    ASSERT_TRUE(info.ok()) << info.status().message();
    for (const auto& [level, from, to] : {std::tuple{0, 3, 9}, std::tuple{0, 17, 39}, std::tuple{1, 3, 30}}) {
      if (level > max_preview_level(*info)) continue;
      const std::string what = describe(*info) + ", level " + std::to_string(level) + " frames " +
                               std::to_string(from) + ".." + std::to_string(to);
      StatusOr<std::vector<std::uint8_t>> part = encode_part(stream.data(), stream.size(), level, from, to);
      ASSERT_TRUE(part.ok()) << what << ": " << part.status().message();
      StatusOr<StreamInfo> got = read_stream_info(part->data(), part->size());
      ASSERT_TRUE(got.ok()) << what << ": " << got.status().message();
      StatusOr<Clip> expected = decode_stream_level(stream.data(), stream.size(), level, from, to);
      ASSERT_TRUE(expected.ok()) << what;
      EXPECT_EQ(got->frames, expected->frames) << what;
      EXPECT_EQ(got->frame_time, expected->frame_time) << what;
      EXPECT_EQ(got->codec, info->codec) << what;
      // Lossless stays lossless, a step stream keeps its step, a max-error
      // stream its bound and shell (issue 19, finding 8), and then holds the
      // bound against the part it was made from.
      EXPECT_EQ(got->mode, info->mode) << what;
      if (info->mode == CodingMode::kStep) {
        EXPECT_EQ(got->step, info->step) << what;
      }
      if (info->mode == CodingMode::kMaxError) {
        EXPECT_EQ(got->max_error, info->max_error) << what;
        EXPECT_EQ(got->shell, info->shell) << what;
        StatusOr<Clip> back = decode_stream(part->data(), part->size());
        ASSERT_TRUE(back.ok()) << what;
        StatusOr<ErrorReport> e = compare_clips(*expected, *back, info->shell);
        ASSERT_TRUE(e.ok()) << what << ": " << e.status().message();
        EXPECT_LE(e->max_position_error, info->max_error) << what;
        EXPECT_LE(e->max_shell_error, info->max_error) << what;
        EXPECT_GT(e->max_position_error, 0.0) << what << ": a lossy re-encode that is exact is suspicious";
      }
      EXPECT_EQ(got->segment_frames, info->segment_frames) << what;
      EXPECT_EQ(got->levels, info->levels) << what;
      EXPECT_EQ(got->lambda, info->lambda) << what;
      if (info->mode == CodingMode::kLossless) {
        StatusOr<Clip> back = decode_stream(part->data(), part->size());
        ASSERT_TRUE(back.ok()) << what;
        EXPECT_TRUE(motion_test::same_values(*back, *expected)) << what;
      }
    }
  }
}

// A part of an IKBP revision-2 stream (format version 2) is revision 2 with the
// source's weights: the same parameter block up to the exponents.
TEST(EncodePart, KeepsTheIkbpRevisionAndWeights) {
  EncodeOptions o;
  o.codec = CodecId::kIkbp;
  o.mode = CodingMode::kStep;
  o.step = 0.5;
  o.ikbp_revision = 2;
  o.ik_velocity = 0.75;
  o.ik_tip_velocity = 0.25;
  const std::vector<std::uint8_t> source =
      motion_test::encode_ok(synth_clip(SynthStyle::kBandai, SynthAction::kWalk, 60), o);
  StatusOr<std::vector<std::uint8_t>> part = encode_part(source.data(), source.size(), 0, 10, 40);
  ASSERT_TRUE(part.ok()) << part.status().message();
  ASSERT_EQ(source[4], 2);
  EXPECT_EQ((*part)[4], 2);
  StatusOr<stream::StreamHeader> a = stream::parse_stream_header(source.data(), source.size());
  StatusOr<stream::StreamHeader> b = stream::parse_stream_header(part->data(), part->size());
  ASSERT_TRUE(a.ok() && b.ok());
  // The block's revision byte and both weights (17 bytes) are the source's.
  ASSERT_GE(a->params.size(), 17u);
  ASSERT_GE(b->params.size(), 17u);
  EXPECT_TRUE(std::equal(a->params.begin(), a->params.begin() + 17, b->params.begin()));
}

}  // namespace
}  // namespace motion
