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

EncodeOptions revision2(CodingMode mode, double value) {
  EncodeOptions o;
  o.codec = CodecId::kIkbp;
  o.mode = mode;
  o.step = value;
  o.max_error = value;
  o.ikbp_revision = 2;
  return o;
}

TEST(IkbpRootShift, SyntheticWalkCodesTheSame) {
  const Clip walk = synth_clip(SynthStyle::kBandai, SynthAction::kWalk, 240);
  expect_invariant(walk, "Hips", revision2(CodingMode::kStep, 0.5), 0.01, 0.01, "synthetic bandai walk, step 0.5");
  expect_invariant(walk, "Hips", revision2(CodingMode::kMaxError, 0.1), 0.03, 0.1, "synthetic bandai walk, E 0.1");
}

TEST(IkbpRootShift, BandaiWalkCodesTheSame) {
  MOTION_REQUIRE_CORPUS();
  StatusOr<Clip> walk = read_bvh_file(std::string(MOTION_CORPUS_DIR) + "/bandai1/dataset-1_walk_normal_001.bvh");
  ASSERT_TRUE(walk.ok()) << walk.status().message();
  expect_invariant(*walk, "Hips", revision2(CodingMode::kStep, 0.5), 0.005, 0.01, "bandai walk, step 0.5");
  expect_invariant(*walk, "Hips", revision2(CodingMode::kMaxError, 0.1), 0.03, 0.1, "bandai walk, E 0.1");
}

}  // namespace
}  // namespace motion
