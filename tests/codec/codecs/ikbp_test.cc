// IKBP on the corpus and on the built-in clips: the bound holds, every trap
// joint (zero-length links, End Sites at 0 0 0, branching chests, position
// channels on every joint) decodes, ranges agree with whole decodes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "bound_checks.h"
#include "motion/bvh.h"
#include "motion/codec.h"
#include "motion/kinematics.h"
#include "motion/metrics.h"
#include "motion/synth.h"
#include "test_support.h"

namespace motion {
namespace {

EncodeOptions ikbp(CodingMode mode, double value) {
  EncodeOptions o;
  o.codec = CodecId::kIkbp;
  o.mode = mode;
  o.step = value;
  o.max_error = value;
  return o;
}

// Encodes, decodes and returns the errors (shell at the default distance).
ErrorReport round_trip(const Clip& clip, const EncodeOptions& o) {
  StatusOr<std::vector<std::uint8_t>> bytes = encode_clip(clip, o);
  EXPECT_TRUE(bytes.ok()) << bytes.status().message();
  if (!bytes.ok()) return {};
  StatusOr<Clip> back = decode_stream(bytes->data(), bytes->size());
  EXPECT_TRUE(back.ok()) << back.status().message();
  if (!back.ok()) return {};
  StatusOr<ErrorReport> err = compare_clips(clip, *back, motion_test::documented_shell(clip));
  EXPECT_TRUE(err.ok());
  return err.ok() ? *err : ErrorReport();
}

// A max-error IKBP stream of `clip` at `e`: a lossy stream (not the lossless
// fallback), joints, End Sites, virtual points and every tip trajectory (read
// from the chunk heads, which can differ from the whole decode's positions)
// within e.
void expect_ikbp_bound(const Clip& clip, double e, const std::string& what) {
  const std::vector<std::uint8_t> bytes = motion_test::encode_ok(clip, ikbp(CodingMode::kMaxError, e));
  motion_test::expect_within_bound(clip, bytes, CodecId::kIkbp, e, motion_test::documented_shell(clip), true,
                                   what + " E=" + std::to_string(e));
}

TEST(Ikbp, BuiltinClipsHoldTheBound) {
  for (const SynthClip& s : builtin_clips()) {
    for (double e : {1.0, 0.1}) expect_ikbp_bound(s.clip, e, s.name);
  }
}

// A tip error along its last link moves no joint, so a search that measured
// only the whole decode let tip trajectories leave the bound: the Python test
// saw 0.33 at E = 0.3118 (this clip, as `motion demo` writes it). The search
// now measures the tips as trajectories read them.
TEST(Ikbp, TipTrajectoriesHoldTheBound) {
  for (const SynthClip& s : builtin_clips()) {
    if (s.name != "walk_cmu") continue;
    StatusOr<Clip> clip = parse_bvh(format_bvh(s.clip));
    ASSERT_TRUE(clip.ok());
    for (double e : {0.311809192638472, 0.3}) expect_ikbp_bound(*clip, e, s.name);
    return;
  }
  FAIL() << "no built-in clip walk_cmu";
}

TEST(Ikbp, StepModeDecodesEveryCorpusClip) {
  MOTION_REQUIRE_CORPUS();
  const std::vector<std::string> files = motion_test::corpus_files();
  for (std::size_t i = 0; i < files.size(); i += motion_test::corpus_stride()) {
    const std::string& path = files[i];
    StatusOr<Clip> clip = read_bvh_file(path);
    ASSERT_TRUE(clip.ok());
    ErrorReport err = round_trip(*clip, ikbp(CodingMode::kStep, 0.2));
    // A 0.2-degree step keeps every joint within a few percent of the height.
    EXPECT_TRUE(std::isfinite(err.max_position_error)) << path;
    EXPECT_LE(err.max_position_error, 0.05 * skeleton_height(*clip)) << path;
  }
}

TEST(Ikbp, CorpusSampleHoldsTheBound) {
  MOTION_REQUIRE_CORPUS();
  const std::vector<std::string> files = motion_test::corpus_files();
  for (std::size_t i = 0; i < files.size(); i += 12) {
    StatusOr<Clip> clip = read_bvh_file(files[i]);
    ASSERT_TRUE(clip.ok());
    expect_ikbp_bound(*clip, 0.1, files[i]);
  }
}

// Bit for bit the parsed input: the clip as a BVH file, parsed back, is what the stream must give.
TEST(Ikbp, LosslessIsExact) {
  StatusOr<Clip> clip = parse_bvh(format_bvh(synth_clip(SynthStyle::kBandai, SynthAction::kDance, 90)));
  ASSERT_TRUE(clip.ok()) << clip.status().message();
  const std::vector<std::uint8_t> bytes = motion_test::encode_ok(*clip, ikbp(CodingMode::kLossless, 0));
  StatusOr<StreamInfo> info = read_stream_info(bytes.data(), bytes.size());
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info->codec, CodecId::kIkbp);
  EXPECT_EQ(info->mode, CodingMode::kLossless);
  StatusOr<Clip> back = decode_stream(bytes.data(), bytes.size());
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_TRUE(back->skeleton.same_as(clip->skeleton));
  ASSERT_EQ(back->values.size(), clip->values.size());
  for (std::size_t i = 0; i < clip->values.size(); ++i) {
    ASSERT_EQ(0, std::memcmp(&back->values[i], &clip->values[i], sizeof(double)))
        << "value " << i << ": " << back->values[i] << " for " << clip->values[i];
  }
}

// A CMU walk of `frames` frames in segments of 64.
StatusOr<std::vector<std::uint8_t>> walk_in_segments(int frames, CodingMode mode) {
  EncodeOptions o = ikbp(mode, 0.1);
  o.segment = 64;
  return encode_clip(synth_clip(SynthStyle::kCmu, SynthAction::kWalk, frames), o);
}

TEST(Ikbp, RangeEqualsTheSliceOfTheWholeDecode) {
  Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 400);
  StatusOr<std::vector<std::uint8_t>> bytes = walk_in_segments(400, CodingMode::kStep);
  ASSERT_TRUE(bytes.ok());
  StatusOr<Clip> whole = decode_stream(bytes->data(), bytes->size());
  StatusOr<Clip> range = decode_stream_range(bytes->data(), bytes->size(), 130, 259);
  ASSERT_TRUE(whole.ok() && range.ok());
  const std::size_t c = static_cast<std::size_t>(clip.channel_count());
  EXPECT_EQ(0, std::memcmp(range->values.data(), whole->values.data() + 130 * c, 130 * c * sizeof(double)));
}

TEST(Ikbp, CorruptedSegmentIsDetected) {
  Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kWalk, 120);
  StatusOr<std::vector<std::uint8_t>> bytes = encode_clip(clip, ikbp(CodingMode::kStep, 0.1));
  ASSERT_TRUE(bytes.ok());
  for (std::size_t i = 0; i < bytes->size(); i += 7) {
    std::vector<std::uint8_t> b = *bytes;
    b[i] ^= 0x08;
    EXPECT_FALSE(decode_stream(b.data(), b.size()).ok()) << "flip at " << i;
  }
}

// A tip's decode stops at the read's last frame (decode_ikbp_tips): a range
// ending anywhere in a chunk gives the same positions as the whole trajectory.
TEST(Ikbp, TipTrajectoryEndingInsideAChunkIsTheSliceOfTheWhole) {
  Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 150);
  StatusOr<std::vector<std::uint8_t>> bytes = walk_in_segments(150, CodingMode::kMaxError);
  ASSERT_TRUE(bytes.ok());
  const int tip = clip.skeleton.find("RightFingerBase_end");
  ASSERT_GE(tip, 0);
  StatusOr<TrajectoryReads> reads = trajectory_reads(bytes->data(), bytes->size(), tip, 0, 149);
  ASSERT_TRUE(reads.ok());
  ASSERT_TRUE(reads->heads_only);
  StatusOr<std::vector<Eigen::Vector3d>> whole = decode_trajectory(bytes->data(), bytes->size(), tip, 0, 149);
  ASSERT_TRUE(whole.ok());
  for (const auto& [from, to] :
       std::vector<std::pair<int, int>>{{0, 0}, {0, 1}, {3, 40}, {0, 63}, {63, 64}, {70, 100}, {10, 130}, {128, 149}}) {
    StatusOr<std::vector<Eigen::Vector3d>> part = decode_trajectory(bytes->data(), bytes->size(), tip, from, to);
    ASSERT_TRUE(part.ok()) << part.status().message();
    const std::vector<Eigen::Vector3d> slice(whole->begin() + from, whole->begin() + to + 1);
    EXPECT_EQ(*part, slice) << from << ".." << to;
  }
}

// A tip's trajectory comes from the chunk heads alone, each checked by its own CRC.
TEST(Ikbp, TipTrajectoryReadsOnlyTheCheckedChunkHeads) {
  Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 200);
  StatusOr<std::vector<std::uint8_t>> bytes = walk_in_segments(200, CodingMode::kMaxError);
  ASSERT_TRUE(bytes.ok());
  StatusOr<StreamInfo> info = read_stream_info(bytes->data(), bytes->size());
  StatusOr<std::vector<std::size_t>> heads = chunk_head_sizes(bytes->data(), bytes->size());
  ASSERT_TRUE(info.ok() && heads.ok());
  ASSERT_EQ(heads->size(), 4u);
  const int tip = clip.skeleton.find("RightFingerBase_end");
  StatusOr<TrajectoryReads> reads = trajectory_reads(bytes->data(), info->header_bytes, tip, 60, 140);
  ASSERT_TRUE(reads.ok());
  EXPECT_TRUE(reads->heads_only);
  EXPECT_EQ(reads->chunks, (std::vector<int>{0, 1, 2}));
  // Everything but the header and the heads zeroed: the same positions.
  std::vector<std::uint8_t> sparse(bytes->size(), 0);
  std::copy_n(bytes->begin(), info->header_bytes, sparse.begin());
  for (std::size_t i = 0; i < heads->size(); ++i) {
    const ChunkInfo& c = info->chunks[i];
    ASSERT_GT((*heads)[i], 9u);
    ASSERT_LT((*heads)[i], c.size);
    std::copy_n(bytes->begin() + static_cast<std::ptrdiff_t>(c.offset), (*heads)[i],
                sparse.begin() + static_cast<std::ptrdiff_t>(c.offset));
  }
  StatusOr<std::vector<Eigen::Vector3d>> full = decode_trajectory(bytes->data(), bytes->size(), tip, 60, 140);
  StatusOr<std::vector<Eigen::Vector3d>> part = decode_trajectory(sparse.data(), sparse.size(), tip, 60, 140);
  ASSERT_TRUE(full.ok() && part.ok()) << part.status().message();
  ASSERT_EQ(full->size(), 81u);
  EXPECT_EQ(*full, *part);
  // A changed byte anywhere in a head is caught by the head's CRC.
  const ChunkInfo& c1 = info->chunks[1];
  for (std::size_t k = 4; k < (*heads)[1]; ++k) {
    std::vector<std::uint8_t> bad = sparse;
    bad[c1.offset + k] ^= 0x10;
    StatusOr<std::vector<Eigen::Vector3d>> p = decode_trajectory(bad.data(), bad.size(), tip, 60, 140);
    ASSERT_FALSE(p.ok()) << "byte " << k;
    EXPECT_NE(p.status().message().find("stream offset"), std::string::npos);
  }
  // A non-tip joint needs whole chunks.
  StatusOr<TrajectoryReads> other =
      trajectory_reads(bytes->data(), info->header_bytes, clip.skeleton.find("RightFingerBase"), 60, 140);
  ASSERT_TRUE(other.ok());
  EXPECT_FALSE(other->heads_only);
}

}  // namespace
}  // namespace motion
