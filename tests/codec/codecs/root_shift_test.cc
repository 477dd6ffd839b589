// The H1 control of issue 21: the same motion elsewhere on the floor codes the
// same. A constant shift of the root's X and Z position channels changes no
// angle, so IKBP's (revision 2) bytes and errors must not change with it. Only
// the rounding of the shifted positions differs, which the closed loop turns
// into noise: bytes within 0.5 % and mean error within 1 % in step mode on the
// Bandai walk of the issue, 1 % on the synthetic walk (smooth motion, few
// residuals, so one flipped rounding weighs more); within 3 % in max-error
// mode (its step search is a noisy function of the step; the mean error
// within 10 %), the bound held.
// Revision 1 moved 12.6 % in bytes and 265 % in mean error on that walk.
//
// FKBC likewise: its joint_Root, whose child Hips carries the actor's position,
// had the step of Hips' OFFSET (94 cm) for its angles, whose error the
// position (about 400 cm away on that walk, 1,160 shifted) swings by its whole
// length; the angles' steps now come from the link's longest length over the
// clip (clip_link_lengths). Before, the shift moved FKBC's mean error by 57 %
// at step 0.5 and its bytes by 8.7 % at E = 0.1 on the walk. What is left is
// the quarter-octave rounding of the exponents (19 % steps): step mode within
// 0.5 % in bytes and 10 % in mean error, max-error mode within 3 % in bytes.
#include <gtest/gtest.h>

#include <cmath>

#include "motion/bvh.h"
#include "motion/codec.h"
#include "motion/metrics.h"
#include "motion/synth.h"
#include "test_support.h"

namespace motion {
namespace {

// The clip with the X and Z position channels of node `name` shifted by `by`.
Clip shifted(const Clip& clip, const std::string& name, double by) {
  Clip out = clip;
  const Node& n = out.skeleton.nodes[static_cast<std::size_t>(out.skeleton.find(name))];
  for (int f = 0; f < out.frames; ++f) {
    for (std::size_t i = 0; i < n.channels.size(); ++i) {
      if (n.channels[i] == Channel::kXposition || n.channels[i] == Channel::kZposition)
        out.frame(f)[n.first_channel + static_cast<int>(i)] += by;
    }
  }
  return out;
}

struct Coded {
  double bytes = 0;
  ErrorReport error;
};

Coded code(const Clip& clip, const EncodeOptions& o) {
  Coded c;
  const std::vector<std::uint8_t> bytes = motion_test::encode_ok(clip, o);
  c.bytes = static_cast<double>(bytes.size());
  StatusOr<Clip> back = decode_stream(bytes.data(), bytes.size());
  EXPECT_TRUE(back.ok()) << back.status().message();
  if (!back.ok()) return c;
  StatusOr<ErrorReport> err = compare_clips(clip, *back, 0.0);
  EXPECT_TRUE(err.ok());
  if (err.ok()) c.error = *err;
  return c;
}

void expect_invariant(const Clip& clip, const std::string& root, const EncodeOptions& o, double bytes_tolerance,
                      double error_tolerance, const std::string& what) {
  const Coded before = code(clip, o);
  const Coded after = code(shifted(clip, root, 1000.0), o);
  EXPECT_NEAR(after.bytes / before.bytes, 1.0, bytes_tolerance)
      << what << ": " << before.bytes << " -> " << after.bytes;
  EXPECT_NEAR(after.error.mean_position_error / before.error.mean_position_error, 1.0, error_tolerance)
      << what << ": mean error " << before.error.mean_position_error << " -> " << after.error.mean_position_error;
  if (o.mode == CodingMode::kMaxError) {
    EXPECT_LE(after.error.max_position_error, o.max_error * (1 + 1e-9)) << what;
  }
}

// Tolerances of the ratios shifted / not shifted: bytes and mean error, in step mode (step 0.5) and max-error mode (E
// 0.1).
struct Tolerances {
  double step_bytes, step_error, bound_bytes, bound_error;
};

// `codec` (IKBP: revision 2) on `clip` and on it shifted, at step 0.5 and at E = 0.1.
void expect_codec_invariant(const Clip& clip, CodecId codec, const Tolerances& t, const std::string& what) {
  EncodeOptions o;
  o.codec = codec;
  if (codec == CodecId::kIkbp) o.ikbp_revision = 2;
  o.mode = CodingMode::kStep;
  o.step = 0.5;
  expect_invariant(clip, "Hips", o, t.step_bytes, t.step_error, what + ", step 0.5");
  o.mode = CodingMode::kMaxError;
  o.max_error = 0.1;
  expect_invariant(clip, "Hips", o, t.bound_bytes, t.bound_error, what + ", E 0.1");
}

Clip bandai_walk() {
  StatusOr<Clip> walk = read_bvh_file(std::string(MOTION_CORPUS_DIR) + "/bandai1/dataset-1_walk_normal_001.bvh");
  EXPECT_TRUE(walk.ok()) << walk.status().message();
  return walk.ok() ? *walk : Clip();
}

TEST(IkbpRootShift, SyntheticWalkCodesTheSame) {
  expect_codec_invariant(synth_clip(SynthStyle::kBandai, SynthAction::kWalk, 240), CodecId::kIkbp,
                         {0.01, 0.01, 0.03, 0.1}, "synthetic bandai walk");
}

TEST(IkbpRootShift, BandaiWalkCodesTheSame) {
  MOTION_REQUIRE_CORPUS();
  expect_codec_invariant(bandai_walk(), CodecId::kIkbp, {0.005, 0.01, 0.03, 0.1}, "bandai walk");
}

TEST(FkbcRootShift, SyntheticWalkCodesTheSame) {
  expect_codec_invariant(synth_clip(SynthStyle::kBandai, SynthAction::kWalk, 240), CodecId::kFkbc,
                         {0.005, 0.1, 0.03, 0.15}, "synthetic bandai walk, FKBC");
}

TEST(FkbcRootShift, BandaiWalkCodesTheSame) {
  MOTION_REQUIRE_CORPUS();
  expect_codec_invariant(bandai_walk(), CodecId::kFkbc, {0.005, 0.1, 0.03, 0.15}, "bandai walk, FKBC");
}

}  // namespace
}  // namespace motion
