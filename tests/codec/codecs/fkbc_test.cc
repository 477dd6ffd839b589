// FKBC and DWT: progressive decoding, ROI, FK compensation, error bounds, bad streams.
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

using motion_test::encode_ok;
using motion_test::same_values;

EncodeOptions step_options(CodecId codec, double step) {
  EncodeOptions o;
  o.codec = codec;
  o.mode = CodingMode::kStep;
  o.step = step;
  return o;
}

// The frames k x stride of `clip`.
Clip every_nth(const Clip& clip, int stride) {
  Clip out = clip;
  out.values.clear();
  out.frames = 0;
  out.frame_time = clip.frame_time * stride;
  for (int f = 0; f < clip.frames; f += stride) {
    out.values.insert(out.values.end(), clip.frame(f), clip.frame(f) + clip.channel_count());
    ++out.frames;
  }
  return out;
}

TEST(Fkbc, MaxErrorHoldsOnJointsEndSitesAndVirtualPoints) {
  for (CodecId codec : {CodecId::kFkbc, CodecId::kDwt}) {
    for (SynthClip s : builtin_clips()) {
      // The first 300 frames (two segments) keep the sanitizer run short.
      s.clip.frames = std::min(s.clip.frames, 300);
      s.clip.values.resize(static_cast<std::size_t>(s.clip.frames) * static_cast<std::size_t>(s.clip.channel_count()));
      EncodeOptions o;
      o.codec = codec;
      o.max_error = 0.002 * skeleton_height(s.clip);
      std::vector<std::uint8_t> bytes = encode_ok(s.clip, o);
      motion_test::expect_within_bound(s.clip, bytes, codec, o.max_error, motion_test::documented_shell(s.clip), false,
                                       s.name + " " + codec_name(codec));
    }
  }
}

TEST(Fkbc, CorpusSampleHoldsTheBound) {
  MOTION_REQUIRE_CORPUS();
  for (const char* name : {"cmu/01_01.bvh", "bandai1/dataset-1_walk_normal_001.bvh"}) {
    StatusOr<Clip> clip = read_bvh_file(motion_test::corpus_dir() + "/" + name);
    ASSERT_TRUE(clip.ok()) << clip.status().message();
    // The first 160 frames in 64-frame segments: three segments (64, 64, 32) in
    // every run, short enough for the sanitizer one.
    ASSERT_GE(clip->frames, 160) << name;
    clip->frames = 160;
    clip->values.resize(static_cast<std::size_t>(clip->frames) * static_cast<std::size_t>(clip->channel_count()));
    EncodeOptions o;
    o.segment = 64;
    o.codec = CodecId::kFkbc;
    o.max_error = 0.1;
    std::vector<std::uint8_t> bytes = encode_ok(*clip, o);
    motion_test::expect_within_bound(*clip, bytes, CodecId::kFkbc, 0.1, motion_test::documented_shell(*clip), false,
                                     name);
    StatusOr<StreamInfo> info = read_stream_info(bytes.data(), bytes.size());
    ASSERT_TRUE(info.ok());
    EXPECT_EQ(info->segments, 3) << name;
    EXPECT_EQ(info->levels, kDefaultWaveletLevels)
        << name << ": expected a progressive stream, not the lossless fallback";
  }
}

TEST(Fkbc, LevelDecodeReadsOnlyItsPrefixAndApproximatesTheSubsampledClip) {
  const Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 600);
  const double height = skeleton_height(clip);
  std::vector<std::uint8_t> bytes = encode_ok(clip, step_options(CodecId::kFkbc, 0.05));
  StatusOr<StreamInfo> info = read_stream_info(bytes.data(), bytes.size());
  ASSERT_TRUE(info.ok());
  ASSERT_EQ(info->levels, 4);
  ASSERT_EQ(info->level_bytes.size(), 5u);
  EXPECT_EQ(info->level_bytes[0], bytes.size());
  for (int level = 1; level <= 4; ++level) {
    EXPECT_LT(info->level_bytes[static_cast<std::size_t>(level)],
              info->level_bytes[static_cast<std::size_t>(level - 1)]);
    // Only the first level_bytes[level] bytes are present: the decode must not need more.
    std::vector<std::uint8_t> prefix(
        bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(info->level_bytes[static_cast<std::size_t>(level)]));
    StatusOr<Clip> lv = decode_stream_level(prefix.data(), prefix.size(), level, 0, clip.frames - 1);
    ASSERT_TRUE(lv.ok()) << "level " << level << ": " << lv.status().message();
    const int stride = 1 << level;
    EXPECT_EQ(lv->frames, (clip.frames + stride - 1) / stride);
    EXPECT_DOUBLE_EQ(lv->frame_time, clip.frame_time * stride);
    StatusOr<ErrorReport> err = compare_clips(every_nth(clip, stride), *lv);
    ASSERT_TRUE(err.ok());
    EXPECT_LT(err->mean_position_error, 0.02 * height) << "level " << level;
    // A full decode from the same prefix fails, naming where the stream ends.
    StatusOr<Clip> full = decode_stream(prefix.data(), prefix.size());
    ASSERT_FALSE(full.ok());
    EXPECT_EQ(full.status().code(), ErrorCode::kTruncated);
  }
  // A level's range is the level decode's slice (frames k x 2^level of [from, to]).
  StatusOr<Clip> whole = decode_stream_level(bytes.data(), bytes.size(), 2, 0, clip.frames - 1);
  StatusOr<Clip> part = decode_stream_level(bytes.data(), bytes.size(), 2, 250, 530);
  ASSERT_TRUE(whole.ok() && part.ok());
  ASSERT_EQ(part->frames, (528 - 252) / 4 + 1);
  EXPECT_EQ(0, std::memcmp(part->frame(0), whole->frame(252 / 4),
                           static_cast<std::size_t>(clip.channel_count()) * sizeof(double)));
}

TEST(Fkbc, RangeEqualsTheSliceOfAWholeDecode) {
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kDance, 700);
  for (CodecId codec : {CodecId::kFkbc, CodecId::kDwt}) {
    std::vector<std::uint8_t> bytes = encode_ok(clip, step_options(codec, 0.2));
    StatusOr<Clip> whole = decode_stream(bytes.data(), bytes.size());
    StatusOr<Clip> range = decode_stream_range(bytes.data(), bytes.size(), 250, 520);
    ASSERT_TRUE(whole.ok() && range.ok());
    ASSERT_EQ(range->frames, 271);
    const std::size_t c = static_cast<std::size_t>(clip.channel_count());
    EXPECT_EQ(0, std::memcmp(range->values.data(), whole->frame(250), 271 * c * sizeof(double))) << codec_name(codec);
  }
}

TEST(Fkbc, PreviewStreamDecodesLikeTheLevelDecode) {
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kKick, 333);
  std::vector<std::uint8_t> bytes = encode_ok(clip, step_options(CodecId::kFkbc, 0.1));
  StatusOr<Clip> lv2 = decode_stream_level(bytes.data(), bytes.size(), 2, 0, clip.frames - 1);
  StatusOr<std::vector<std::uint8_t>> p1 = preview_stream(bytes.data(), bytes.size(), 1);
  ASSERT_TRUE(lv2.ok() && p1.ok()) << p1.status().message();
  StatusOr<StreamInfo> info = read_stream_info(p1->data(), p1->size());
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info->levels, 3);
  EXPECT_EQ(info->frames, 167);
  // The preview of the preview at level 1 is level 2 of the original, exactly.
  StatusOr<std::vector<std::uint8_t>> p2 = preview_stream(p1->data(), p1->size(), 1);
  ASSERT_TRUE(p2.ok()) << p2.status().message();
  StatusOr<Clip> a = decode_stream(p2->data(), p2->size());
  StatusOr<Clip> b = decode_stream_level(p1->data(), p1->size(), 1, 0, info->frames - 1);
  ASSERT_TRUE(a.ok() && b.ok()) << a.status().message();
  EXPECT_TRUE(same_values(*a, *lv2));
  EXPECT_TRUE(same_values(*b, *lv2));
  EXPECT_DOUBLE_EQ(a->frame_time, lv2->frame_time);
}

// Max position error over `nodes` and frames [from, to].
double max_error_at(const Clip& a, const Clip& b, const std::vector<int>& nodes, int from, int to) {
  double worst = 0;
  std::vector<Transform> wa;
  std::vector<Transform> wb;
  for (int f = from; f <= to; ++f) {
    world_transforms(a.skeleton, a.frame(f), a.position_rule, &wa);
    world_transforms(b.skeleton, b.frame(f), b.position_rule, &wb);
    for (int n : nodes) {
      worst = std::max(
          worst, (wa[static_cast<std::size_t>(n)].translation - wb[static_cast<std::size_t>(n)].translation).norm());
    }
  }
  return worst;
}

TEST(Fkbc, RoiJointsAndFramesComeBackFiner) {
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kWalk, 300);
  EncodeOptions plain = step_options(CodecId::kFkbc, 0.5);
  std::vector<std::uint8_t> base = encode_ok(clip, plain);
  const std::vector<std::string> names = {"Hand_L", "Hand_R"};
  std::vector<int> nodes;
  for (const std::string& n : names) nodes.push_back(clip.skeleton.find(n));
  ASSERT_GE(nodes[0], 0);
  EncodeOptions roi = plain;
  roi.roi_joints = names;
  std::vector<std::uint8_t> with_joints = encode_ok(clip, roi);
  EncodeOptions frames = plain;
  frames.roi_frames = {{100, 140}};
  std::vector<std::uint8_t> with_frames = encode_ok(clip, frames);
  StatusOr<Clip> b = decode_stream(base.data(), base.size());
  StatusOr<Clip> j = decode_stream(with_joints.data(), with_joints.size());
  StatusOr<Clip> f = decode_stream(with_frames.data(), with_frames.size());
  ASSERT_TRUE(b.ok() && j.ok() && f.ok());
  EXPECT_LT(max_error_at(clip, *j, nodes, 0, 299), 0.5 * max_error_at(clip, *b, nodes, 0, 299));
  std::vector<int> all;
  for (int i = 0; i < clip.skeleton.node_count(); ++i) all.push_back(i);
  EXPECT_LT(max_error_at(clip, *f, all, 100, 140), 0.5 * max_error_at(clip, *b, all, 100, 140));
  EXPECT_GT(with_joints.size(), base.size());
  EXPECT_GT(with_frames.size(), base.size());
  // Unknown joints and bad ranges are refused.
  EncodeOptions bad = plain;
  bad.roi_joints = {"NoSuchJoint"};
  EXPECT_EQ(encode_clip(clip, bad).status().code(), ErrorCode::kInvalidArgument);
  bad = plain;
  bad.roi_frames = {{10, 400}};
  EXPECT_EQ(encode_clip(clip, bad).status().code(), ErrorCode::kInvalidArgument);
  bad = step_options(CodecId::kIkbp, 0.5);
  bad.roi_frames = {{10, 20}};
  EXPECT_EQ(encode_clip(clip, bad).status().code(), ErrorCode::kInvalidArgument);
}

TEST(Fkbc, FkCompensationLowersEndEffectorError) {
  const Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kDance, 300);
  EncodeOptions on = step_options(CodecId::kFkbc, 0.5);
  EncodeOptions off = on;
  off.fk_compensation = false;
  std::vector<std::uint8_t> a = encode_ok(clip, on);
  std::vector<std::uint8_t> b = encode_ok(clip, off);
  StatusOr<Clip> da = decode_stream(a.data(), a.size());
  StatusOr<Clip> db = decode_stream(b.data(), b.size());
  ASSERT_TRUE(da.ok() && db.ok());
  StatusOr<ErrorReport> ea = compare_clips(clip, *da);
  StatusOr<ErrorReport> eb = compare_clips(clip, *db);
  ASSERT_TRUE(ea.ok() && eb.ok());
  double mean_on = 0;
  double mean_off = 0;
  for (std::size_t i = 0; i < ea->end_effectors.size(); ++i) {
    mean_on += ea->end_effectors[i].mean_position_error;
    mean_off += eb->end_effectors[i].mean_position_error;
  }
  EXPECT_LT(mean_on, 0.7 * mean_off);
}

TEST(Fkbc, EveryChunkIsCheckedAndEncodingIsDeterministic) {
  const Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 300);
  const EncodeOptions o = step_options(CodecId::kFkbc, 0.2);
  std::vector<std::uint8_t> bytes = encode_ok(clip, o);
  EXPECT_EQ(bytes, encode_ok(clip, o));
  StatusOr<StreamInfo> info = read_stream_info(bytes.data(), bytes.size());
  ASSERT_TRUE(info.ok());
  for (const ChunkInfo& c : info->chunks) {
    std::vector<std::uint8_t> bad = bytes;
    bad[c.offset + c.size / 2] ^= 0x10;
    StatusOr<Clip> back = decode_stream(bad.data(), bad.size());
    ASSERT_FALSE(back.ok()) << "chunk at " << c.offset;
    EXPECT_EQ(back.status().code(), ErrorCode::kChecksum);
    EXPECT_NE(back.status().message().find("stream offset"), std::string::npos);
  }
  // Segments must hold whole level frames.
  EncodeOptions odd = o;
  odd.segment = 100;
  EXPECT_EQ(encode_clip(clip, odd).status().code(), ErrorCode::kInvalidArgument);
  odd.levels = 2;
  EXPECT_TRUE(encode_clip(clip, odd).ok());
}

TEST(Fkbc, LosslessStreamsAreBitExact) {
  const Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kKick, 200);
  for (CodecId codec : {CodecId::kFkbc, CodecId::kDwt}) {
    EncodeOptions o;
    o.codec = codec;
    o.mode = CodingMode::kLossless;
    std::vector<std::uint8_t> bytes = encode_ok(clip, o);
    StatusOr<Clip> back = decode_stream(bytes.data(), bytes.size());
    ASSERT_TRUE(back.ok()) << codec_name(codec) << ": " << back.status().message();
    EXPECT_TRUE(same_values(clip, *back)) << codec_name(codec);
    StatusOr<Clip> lv = decode_stream_level(bytes.data(), bytes.size(), 2, 0, clip.frames - 1);
    ASSERT_TRUE(lv.ok()) << lv.status().message();
    EXPECT_EQ(
        0, std::memcmp(lv->frame(1), clip.frame(4), static_cast<std::size_t>(clip.channel_count()) * sizeof(double)));
  }
}

TEST(Fkbc, ShortClipsAndSegmentsDecode) {
  for (int frames : {1, 2, 3, 17, 257}) {
    const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kWalk, frames);
    std::vector<std::uint8_t> bytes = encode_ok(clip, step_options(CodecId::kFkbc, 0.2));
    StatusOr<Clip> back = decode_stream(bytes.data(), bytes.size());
    ASSERT_TRUE(back.ok()) << frames << ": " << back.status().message();
    EXPECT_EQ(back->frames, frames);
    StatusOr<Clip> lv = decode_stream_level(bytes.data(), bytes.size(), 4, 0, frames - 1);
    ASSERT_TRUE(lv.ok()) << frames << ": " << lv.status().message();
    EXPECT_EQ(lv->frames, (frames + 15) / 16);
  }
}

// Format version 2: each wavelet chunk that holds a band is coded by the
// smaller of the range coder and rANS, or by rANS with favour_speed; the
// coefficients, so the decoded values, are the same either way.
TEST(FkbcCoders, EachChunkIsTheSmallerCoderAndFavourSpeedUsesRansThroughout) {
  const Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 900);
  EncodeOptions o;
  o.codec = CodecId::kFkbc;
  o.mode = CodingMode::kStep;
  o.step = 0.05;
  o.levels = 3;
  o.segment = 512;
  const std::vector<std::uint8_t> smaller = motion_test::encode_ok(clip, o);
  o.favour_speed = true;
  const std::vector<std::uint8_t> fast = motion_test::encode_ok(clip, o);
  StatusOr<StreamInfo> a = read_stream_info(smaller.data(), smaller.size());
  StatusOr<StreamInfo> b = read_stream_info(fast.data(), fast.size());
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->chunks.size(), b->chunks.size());
  int rans_in_smaller = 0;
  int rans_in_fast = 0;
  for (std::size_t k = 0; k < a->chunks.size(); ++k) {
    EXPECT_LE(a->chunks[k].size, b->chunks[k].size) << "chunk " << k;
    if (a->chunks[k].coder == 1) {
      EXPECT_EQ(a->chunks[k].size, b->chunks[k].size) << "chunk " << k;
    }
    rans_in_smaller += a->chunks[k].coder;
    rans_in_fast += b->chunks[k].coder;
  }
  EXPECT_EQ(a->format_version, rans_in_smaller > 0 ? 2 : 1);
  EXPECT_EQ(b->format_version, 2);
  // Every chunk but the empty levels of a short last segment holds a band: 2 segments x 4 levels, less none.
  EXPECT_EQ(rans_in_fast, static_cast<int>(b->chunks.size()));
  StatusOr<Clip> da = decode_stream(smaller.data(), smaller.size());
  StatusOr<Clip> db = decode_stream(fast.data(), fast.size());
  ASSERT_TRUE(da.ok() && db.ok()) << db.status().message();
  EXPECT_EQ(da->values, db->values);
}

}  // namespace
}  // namespace motion
