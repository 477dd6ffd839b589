// IBKF: PCHIP, the per-channel bound at --step, --max-error, range decodes,
// corrupt chunks, determinism and the key-frame count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "bound_checks.h"
#include "codecs/ibkf/ibkf_decoder.h"
#include "codecs/ibkf/ibkf_model.h"
#include "entropy/range_encoder.h"
#include "entropy/residual_encoder.h"
#include "interpolate/pchip.h"
#include "motion/bvh.h"
#include "motion/codec.h"
#include "motion/kinematics.h"
#include "motion/metrics.h"
#include "motion/synth.h"
#include "stream/stream_header.h"
#include "test_support.h"

namespace motion {
namespace {

using motion_test::encode_ok;
using motion_test::same_values;

EncodeOptions step_options(double step, int segment = 0) {
  EncodeOptions o;
  o.codec = CodecId::kIbkf;
  o.mode = CodingMode::kStep;
  o.step = step;
  o.segment = segment;
  return o;
}

Clip decode_ok(const std::vector<std::uint8_t>& bytes) {
  StatusOr<Clip> back = decode_stream(bytes.data(), bytes.size());
  EXPECT_TRUE(back.ok()) << back.status().message();
  return back.ok() ? *back : Clip();
}

// Key frames kept over every chunk of a lossy IBKF stream.
int key_frames(const std::vector<std::uint8_t>& bytes) {
  StatusOr<stream::StreamHeader> h = stream::parse_stream_header(bytes.data(), bytes.size());
  EXPECT_TRUE(h.ok()) << h.status().message();
  if (!h.ok()) return -1;
  int total = 0;
  for (std::size_t i = 0; i < h->chunks.size(); ++i) {
    const stream::ChunkEntry& c = h->chunks[i];
    StatusOr<std::vector<int>> keys = codecs::ibkf_chunk_keys(*h, i, bytes.data() + c.offset, c.size);
    EXPECT_TRUE(keys.ok()) << keys.status().message();
    if (!keys.ok()) return -1;
    EXPECT_EQ(keys->front(), 0);
    EXPECT_EQ(keys->back(), static_cast<int>(c.frames) - 1);
    total += static_cast<int>(keys->size());
  }
  return total;
}

Clip corpus_clip(const std::string& name) {
  StatusOr<Clip> clip = read_bvh_file(motion_test::corpus_dir() + "/" + name);
  EXPECT_TRUE(clip.ok()) << clip.status().message();
  return clip.ok() ? *clip : Clip();
}

// --- PCHIP ---------------------------------------------------------------

TEST(Pchip, MatchesHandComputedSlopesAndValues) {
  // x = 0 1 3, y = 0 2 3: h = 1 2, delta = 2 0.5.
  // Interior: w1 = 2*2 + 1 = 5, w2 = 2 + 2*1 = 4, d1 = 9 / (5/2 + 4/0.5) = 6/7.
  EXPECT_DOUBLE_EQ(codecs::pchip_interior_slope(1, 2, 2, 0.5), 6.0 / 7.0);
  // Start: ((2 + 2) 2 - 0.5) / 3 = 2.5; end: (5 * 0.5 - 2 * 2) / 3 < 0, against delta: 0.
  EXPECT_DOUBLE_EQ(codecs::pchip_end_slope(1, 2, 2, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(codecs::pchip_end_slope(2, 0.5, 1, 2), 0.0);
  // A peak: the slope there is 0; the end slope is limited to 3 delta_0.
  EXPECT_DOUBLE_EQ(codecs::pchip_interior_slope(1, 1, 1, -11), 0.0);
  EXPECT_DOUBLE_EQ(codecs::pchip_end_slope(1, 1, 1, -11), 3.0);  // (3 + 11) / 2 = 7 > 3
  EXPECT_DOUBLE_EQ(codecs::pchip_end_slope(1, 1, 1, -1), 2.0);   // (3 + 1) / 2 = 2 <= 3
  // Midpoints: [0, 1]: 1 + (2.5 - 6/7) / 8 = 135/112; [1, 3]: 2.5 + 2 (6/7) / 8 = 19/7.
  const std::vector<double> v = codecs::pchip({0, 1, 3}, {0, 2, 3}, {0.5, 2.0, 0.0, 3.0});
  EXPECT_NEAR(v[0], 135.0 / 112.0, 1e-15);
  EXPECT_NEAR(v[1], 19.0 / 7.0, 1e-15);
  EXPECT_NEAR(v[2], 0.0, 1e-15);
  EXPECT_NEAR(v[3], 3.0, 1e-15);
  // Two knots: a straight line; one knot: a constant.
  EXPECT_NEAR(codecs::pchip({2, 6}, {1, 3}, {3})[0], 1.5, 1e-15);
  EXPECT_EQ(codecs::pchip({2}, {7}, {0, 9}), (std::vector<double>{7, 7}));
}

TEST(Pchip, IsMonotoneWhereTheDataAreAndStaysWithinEachInterval) {
  // Deterministic pseudo-random knots: a rising run, a plateau, a falling run.
  std::vector<double> x{0};
  std::vector<double> y{0};
  std::uint32_t s = 12345;
  const auto next = [&]() {
    s = s * 1664525u + 1013904223u;
    return static_cast<double>(s >> 8) / 16777216.0;
  };
  for (int i = 0; i < 40; ++i) {
    x.push_back(x.back() + 1 + std::floor(next() * 9));
    const double step = i < 15 ? next() * next() * 10 : (i < 20 ? 0.0 : -next() * 5);
    y.push_back(y.back() + step);
  }
  std::vector<double> t;
  for (double v = x.front(); v <= x.back(); v += 0.125) t.push_back(v);
  const std::vector<double> p = codecs::pchip(x, y, t);
  std::size_t k = 0;
  for (std::size_t j = 0; j < t.size(); ++j) {
    while (k + 2 < x.size() && t[j] > x[k + 1]) ++k;
    const double lo = std::min(y[k], y[k + 1]);
    const double hi = std::max(y[k], y[k + 1]);
    EXPECT_GE(p[j], lo - 1e-12) << "t = " << t[j];
    EXPECT_LE(p[j], hi + 1e-12) << "t = " << t[j];
    if (j > 0 && t[j - 1] >= x[k]) {
      const double d = p[j] - p[j - 1];
      const double rise = y[k + 1] - y[k];
      EXPECT_GE(rise >= 0 ? d : -d, -1e-12) << "t = " << t[j];
      if (rise == 0) {
        EXPECT_NEAR(d, 0.0, 1e-12) << "t = " << t[j];
      }
    }
  }
}

// --- the codec -------------------------------------------------------------

// The documented promise at --step S (docs/codecs.md, IBKF): every channel of
// every frame within 2 step_c of the input, rotations modulo 360, step_c from the
// documented lever-arm rule (bound_checks.h), neither from the planner nor from
// the encoder's tolerance constant.
constexpr double kPromisedSteps = 2.0;

// `min_used`: the worst error must reach this (the bound is used, not far from it).
void expect_channels_within_steps(const Clip& clip, const Clip& back, double step, const std::string& what,
                                  double min_used = 0.25) {
  ASSERT_EQ(back.frames, clip.frames) << what;
  const std::vector<int> e = motion_test::documented_step_exponents(clip.skeleton);
  const int channels = clip.channel_count();
  double worst = 0;  // in steps
  for (int f = 0; f < clip.frames; ++f) {
    for (int c = 0; c < channels; ++c) {
      const double sc = step * std::exp2(e[static_cast<std::size_t>(c)] / 4.0);
      const double d = motion_test::channel_difference(clip.skeleton, c, back.frame(f)[c], clip.frame(f)[c]);
      worst = std::max(worst, std::fabs(d) / sc);
    }
  }
  EXPECT_LE(worst, kPromisedSteps * (1 + 1e-9)) << what;
  EXPECT_GE(worst, min_used) << what << ": the bound should be nearly used, not far from it";
}

TEST(Ibkf, StepKeepsEveryChannelWithinItsStepWithFewKeys) {
  for (const SynthClip& s : builtin_clips()) {
    for (double step : {0.05, 0.5}) {
      std::vector<std::uint8_t> bytes = encode_ok(s.clip, step_options(step));
      const Clip back = decode_ok(bytes);
      expect_channels_within_steps(s.clip, back, step, s.name + " step " + std::to_string(step));
      StatusOr<StreamInfo> info = read_stream_info(bytes.data(), bytes.size());
      ASSERT_TRUE(info.ok());
      EXPECT_EQ(info->codec, CodecId::kIbkf);
      EXPECT_EQ(info->mode, CodingMode::kStep);
      const int keys = key_frames(bytes);
      EXPECT_LE(keys, s.clip.frames);
      if (step >= 0.5) {
        EXPECT_LT(keys, s.clip.frames / 2) << s.name << ": smooth motion needs few keys";
      }
      EXPECT_GE(keys, 2 * info->segments);
    }
  }
}

TEST(Ibkf, StepBoundHoldsOnTheCorpusSample) {
  MOTION_REQUIRE_CORPUS();
  const Clip clip = corpus_clip("cmu/01_01.bvh");
  std::vector<std::uint8_t> bytes = encode_ok(clip, step_options(0.5));
  expect_channels_within_steps(clip, decode_ok(bytes), 0.5, "01_01");
}

TEST(Ibkf, MaxErrorHoldsOnJointsEndSitesAndVirtualPoints) {
  for (const SynthClip& s : builtin_clips()) {
    EncodeOptions o;
    o.codec = CodecId::kIbkf;
    o.max_error = 0.002 * skeleton_height(s.clip);
    std::vector<std::uint8_t> bytes = encode_ok(s.clip, o);
    motion_test::expect_within_bound(s.clip, bytes, CodecId::kIbkf, o.max_error, motion_test::documented_shell(s.clip),
                                     false, s.name);
  }
}

TEST(Ibkf, MaxErrorHoldsOnTheCorpusSample) {
  MOTION_REQUIRE_CORPUS();
  const Clip clip = corpus_clip("cmu/01_01.bvh");
  EncodeOptions o;
  o.codec = CodecId::kIbkf;
  o.max_error = 0.1;
  std::vector<std::uint8_t> bytes = encode_ok(clip, o);
  motion_test::expect_within_bound(clip, bytes, CodecId::kIbkf, 0.1, motion_test::documented_shell(clip), false,
                                   "01_01");
  EXPECT_LT(key_frames(bytes), clip.frames);
}

TEST(Ibkf, LosslessIsBitExactUnderTheIbkfId) {
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kKick, 90);
  EncodeOptions o;
  o.codec = CodecId::kIbkf;
  o.mode = CodingMode::kLossless;
  std::vector<std::uint8_t> bytes = encode_ok(clip, o);
  EXPECT_TRUE(same_values(clip, decode_ok(bytes)));
  StatusOr<StreamInfo> info = read_stream_info(bytes.data(), bytes.size());
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info->codec, CodecId::kIbkf);
}

TEST(Ibkf, RangeEqualsTheSliceOfAWholeDecode) {
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kDance, 300);
  std::vector<std::uint8_t> bytes = encode_ok(clip, step_options(0.2, 50));
  const Clip whole = decode_ok(bytes);
  const std::size_t c = static_cast<std::size_t>(clip.channel_count());
  for (auto [from, to] : {std::pair{120, 179}, std::pair{30, 130}, std::pair{299, 299}, std::pair{0, 299}}) {
    StatusOr<Clip> range = decode_stream_range(bytes.data(), bytes.size(), from, to);
    ASSERT_TRUE(range.ok()) << range.status().message();
    ASSERT_EQ(range->frames, to - from + 1);
    EXPECT_EQ(0, std::memcmp(range->values.data(), whole.values.data() + static_cast<std::size_t>(from) * c,
                             range->values.size() * sizeof(double)))
        << from << ".." << to;
  }
}

TEST(Ibkf, ShortClipsSegmentsAndLongStaticSegmentsDecode) {
  for (int frames : {1, 2, 3, 7}) {
    for (int segment : {0, 1, 2, 3}) {
      const Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, frames);
      std::vector<std::uint8_t> bytes = encode_ok(clip, step_options(0.5, segment));
      expect_channels_within_steps(clip, decode_ok(bytes), 0.5,
                                   std::to_string(frames) + " frames, segment " + std::to_string(segment), 0.0);
    }
  }
  // Frames x channels beyond the reader's 65536 + 728 x bytes: the chunk is padded.
  Clip still = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 1);
  const std::vector<double> row = still.values;
  for (int f = 1; f < 3000; ++f) still.values.insert(still.values.end(), row.begin(), row.end());
  still.frames = 3000;
  std::vector<std::uint8_t> bytes = encode_ok(still, step_options(0.5, 3000));
  EXPECT_EQ(key_frames(bytes), 2);
  EXPECT_EQ(decode_ok(bytes).frames, 3000);
}

TEST(Ibkf, CorruptChunksFailWithAnOffset) {
  const Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 120);
  std::vector<std::uint8_t> bytes = encode_ok(clip, step_options(0.3, 60));
  const Clip whole = decode_ok(bytes);
  StatusOr<stream::StreamHeader> h = stream::parse_stream_header(bytes.data(), bytes.size());
  ASSERT_TRUE(h.ok());
  ASSERT_EQ(h->chunks.size(), 2u);
  // Through the API the chunk index's CRC catches any change.
  {
    std::vector<std::uint8_t> b = bytes;
    b[h->header_size + 9] ^= 0x10;
    StatusOr<Clip> r = decode_stream(b.data(), b.size());
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), ErrorCode::kChecksum);
    EXPECT_NE(r.status().message().find("stream offset"), std::string::npos);
  }
  // The chunk decoder itself: every flipped bit fails or changes nothing.
  const stream::ChunkEntry& c = h->chunks[1];
  const std::size_t channels = static_cast<std::size_t>(clip.channel_count());
  std::vector<double> rows(c.frames * channels);
  int failed = 0;
  int flips = 0;
  for (std::size_t i = 0; i < c.size; ++i) {
    for (int bit = 0; bit < 8; bit += 3) {
      std::vector<std::uint8_t> chunk(bytes.begin() + static_cast<std::ptrdiff_t>(c.offset),
                                      bytes.begin() + static_cast<std::ptrdiff_t>(c.offset + c.size));
      chunk[i] ^= static_cast<std::uint8_t>(1u << bit);
      ++flips;
      Status s = codecs::decode_ibkf_chunk(*h, 1, chunk.data(), chunk.size(), rows.data());
      if (s.ok()) {
        EXPECT_EQ(0, std::memcmp(rows.data(), whole.frame(60), rows.size() * sizeof(double))) << "byte " << i;
        continue;
      }
      ++failed;
      EXPECT_TRUE(s.code() == ErrorCode::kChecksum || s.code() == ErrorCode::kCorrupt ||
                  s.code() == ErrorCode::kTruncated)
          << s.message();
      EXPECT_NE(s.message().find("stream offset"), std::string::npos) << s.message();
    }
  }
  EXPECT_GT(failed, flips * 9 / 10);
  // Cut short.
  for (std::size_t n = 0; n < c.size; n += 1 + n / 8) {
    EXPECT_FALSE(codecs::decode_ibkf_chunk(*h, 1, bytes.data() + c.offset, n, rows.data()).ok()) << n << " bytes";
  }
  // A gap past the segment's end is corrupt, not a crash.
  entropy::RangeEncoder rc;
  entropy::ResidualModel gap;
  entropy::encode_residual(rc, gap, 1000);
  std::vector<std::uint8_t> forged = codecs::with_checksum(0, rc.finish());
  Status s = codecs::decode_ibkf_chunk(*h, 1, forged.data(), forged.size(), rows.data());
  EXPECT_EQ(s.code(), ErrorCode::kCorrupt) << s.message();
  EXPECT_NE(s.message().find("stream offset " + std::to_string(c.offset + 4) + ": key-frame gap 1000"),
            std::string::npos)
      << s.message();
}

TEST(Ibkf, EncodingIsDeterministic) {
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kWalk, 200);
  EXPECT_EQ(encode_ok(clip, step_options(0.4)), encode_ok(clip, step_options(0.4)));
  EncodeOptions o;
  o.codec = CodecId::kIbkf;
  o.max_error = 0.3;
  EXPECT_EQ(encode_ok(clip, o), encode_ok(clip, o));
}

TEST(Ibkf, KeyFramesFallAsTheStepGrows) {
  const Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kKick, 480);
  int last = clip.frames + 1;
  std::size_t last_bytes = 0;
  for (double step : {0.01, 0.1, 1.0, 10.0}) {
    std::vector<std::uint8_t> bytes = encode_ok(clip, step_options(step));
    const int keys = key_frames(bytes);
    EXPECT_LT(keys, last) << "step " << step;
    if (last_bytes > 0) {
      EXPECT_LT(bytes.size(), last_bytes) << "step " << step;
    }
    last = keys;
    last_bytes = bytes.size();
  }
  EXPECT_LE(last, 12);  // 10 degrees: little more than each segment's two ends
}

}  // namespace
}  // namespace motion
