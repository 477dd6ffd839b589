// Checks of a lossy stream against what the test asked for, with no trivial
// path: the stream's codec and mode are the requested ones (not the lossless
// fallback), the values are lossy, joints, End Sites and virtual points are
// measured at a shell distance the test computes itself (docs/codecs.md: the
// default is kDefaultShellFraction x skeleton height), and every tip that
// decode_trajectory reads from chunk heads is measured as it reads it.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "motion/codec.h"
#include "motion/kinematics.h"
#include "motion/metrics.h"

namespace motion_test {

// The default virtual-point distance by the documented rule, never the encoder's report.
inline double documented_shell(const motion::Clip& clip) {
  return motion::kDefaultShellFraction * motion::skeleton_height(clip);
}

// The tips of the end effectors by the documented rule (docs/codecs.md, IKBP 2.):
// each End Site, or its parent joint when the End Site is at 0 0 0.
inline std::vector<int> documented_tips(const motion::Skeleton& sk) {
  std::vector<int> tips;
  for (int i = 0; i < sk.node_count(); ++i) {
    const motion::Node& n = sk.nodes[static_cast<std::size_t>(i)];
    if (!n.is_end_site || n.parent < 0) continue;
    tips.push_back(n.offset.norm() > 0 ? i : n.parent);
  }
  std::sort(tips.begin(), tips.end());
  tips.erase(std::unique(tips.begin(), tips.end()), tips.end());
  return tips;
}

// The step exponents of docs/codecs.md ("Modes", Step), computed here, not by the
// planner: a rotation channel of joint j has step S * 2^(e/4), e = round(4 log2(
// clamp(ref / arm, 1/16, 16))), `arm` the reach below j (the longest sum of link
// lengths down to any node below it, at least `shell`) and `ref` half the longest
// reach from a root; position channels have e = 0 (the base step S).
inline double documented_reach(const motion::Skeleton& sk, int node) {
  double best = 0;
  for (int c : sk.nodes[static_cast<std::size_t>(node)].children) {
    best = std::max(best, sk.nodes[static_cast<std::size_t>(c)].offset.norm() + documented_reach(sk, c));
  }
  return best;
}

inline std::vector<int> documented_step_exponents(const motion::Skeleton& sk, double shell = 0.0) {
  double ref = 0;
  for (int i = 0; i < sk.node_count(); ++i) {
    if (sk.nodes[static_cast<std::size_t>(i)].parent < 0) ref = std::max(ref, documented_reach(sk, i));
  }
  ref *= 0.5;
  std::vector<int> e(static_cast<std::size_t>(sk.channel_count()), 0);
  for (int i = 0; i < sk.node_count(); ++i) {
    const motion::Node& n = sk.nodes[static_cast<std::size_t>(i)];
    const double arm = std::max(documented_reach(sk, i), shell);
    const double ratio = arm > 0 ? std::clamp(ref / arm, 1.0 / 16.0, 16.0) : 16.0;
    for (std::size_t c = 0; c < n.channels.size(); ++c) {
      if (motion::is_rotation(n.channels[c])) {
        e[static_cast<std::size_t>(n.first_channel) + c] = static_cast<int>(std::lround(4.0 * std::log2(ratio)));
      }
    }
  }
  return e;
}

// The difference of a decoded channel value from the original; rotation channels modulo 360.
inline double channel_difference(const motion::Skeleton& sk, int channel, double decoded, double original) {
  double d = decoded - original;
  for (const motion::Node& n : sk.nodes) {
    const int k = channel - n.first_channel;
    if (k >= 0 && k < static_cast<int>(n.channels.size()) &&
        motion::is_rotation(n.channels[static_cast<std::size_t>(k)])) {
      d -= 360.0 * std::round(d / 360.0);
    }
  }
  return d;
}

struct BoundResult {
  double joints = -1;  // joints and End Sites of the whole decode
  double shell = -1;   // virtual points of the whole decode
  double tips = -1;    // tip trajectories read from the chunk heads; -1 without tips
  int tip_count = 0;
};

// Checks `bytes` (a stream of `clip` encoded by `codec` with --max-error `bound`)
// against `bound`, with virtual points at `shell`. `codes_tips`: the codec codes
// the tips by position (IKBP), so at least one tip must be read from the heads.
inline BoundResult expect_within_bound(const motion::Clip& clip, const std::vector<std::uint8_t>& bytes,
                                       motion::CodecId codec, double bound, double shell, bool codes_tips,
                                       const std::string& what) {
  BoundResult out;
  motion::StatusOr<motion::StreamInfo> info = motion::read_stream_info(bytes.data(), bytes.size());
  EXPECT_TRUE(info.ok()) << what << ": " << info.status().message();
  if (!info.ok()) return out;
  EXPECT_EQ(info->codec, codec) << what;
  EXPECT_EQ(info->mode, motion::CodingMode::kMaxError) << what << ": the lossless fallback, not a max-error stream";
  motion::StatusOr<motion::Clip> back = motion::decode_stream(bytes.data(), bytes.size());
  EXPECT_TRUE(back.ok()) << what << ": " << back.status().message();
  if (!back.ok()) return out;
  motion::StatusOr<motion::ErrorReport> err = motion::compare_clips(clip, *back, shell);
  EXPECT_TRUE(err.ok()) << what << ": " << err.status().message();
  if (!err.ok()) return out;
  out.joints = err->max_position_error;
  out.shell = err->max_shell_error;
  EXPECT_LE(out.joints, bound) << what << ": joints and End Sites";
  EXPECT_LE(out.shell, bound) << what << ": virtual points at " << shell;
  EXPECT_GT(out.joints, 0.0) << what << ": a lossy stream that loses nothing";
  if (shell > 0) {
    EXPECT_GT(out.shell, 0.0) << what << ": no virtual point was measured";
  }

  std::vector<motion::Transform> w;
  std::vector<std::vector<motion::Transform>> world(static_cast<std::size_t>(clip.frames));
  for (int f = 0; f < clip.frames; ++f) {
    motion::world_transforms(clip.skeleton, clip.frame(f), clip.position_rule, &w);
    world[static_cast<std::size_t>(f)] = w;
  }
  const std::vector<int> tips = documented_tips(clip.skeleton);
  for (int node = 0; node < clip.skeleton.node_count(); ++node) {
    motion::StatusOr<motion::TrajectoryReads> reads =
        motion::trajectory_reads(bytes.data(), bytes.size(), node, 0, clip.frames - 1);
    EXPECT_TRUE(reads.ok()) << what << ": " << reads.status().message();
    if (!reads.ok()) continue;
    const bool documented = std::binary_search(tips.begin(), tips.end(), node);
    if (codes_tips && documented) {
      EXPECT_TRUE(reads->heads_only) << what << ": the tip " << clip.skeleton.nodes[static_cast<std::size_t>(node)].name
                                     << " is not read from the chunk heads";
    }
    if (!codes_tips) {
      EXPECT_FALSE(reads->heads_only) << what << ": a codec without tips has chunk heads";
    }
    if (!reads->heads_only) continue;
    motion::StatusOr<std::vector<Eigen::Vector3d>> tip =
        motion::decode_trajectory(bytes.data(), bytes.size(), node, 0, clip.frames - 1);
    EXPECT_TRUE(tip.ok()) << what << ": " << tip.status().message();
    if (!tip.ok()) continue;
    EXPECT_EQ(tip->size(), static_cast<std::size_t>(clip.frames)) << what;
    if (tip->size() != static_cast<std::size_t>(clip.frames)) continue;
    ++out.tip_count;
    out.tips = std::max(out.tips, 0.0);
    for (int f = 0; f < clip.frames; ++f) {
      const Eigen::Vector3d& truth = world[static_cast<std::size_t>(f)][static_cast<std::size_t>(node)].translation;
      out.tips = std::max(out.tips, ((*tip)[static_cast<std::size_t>(f)] - truth).norm());
    }
  }
  if (codes_tips) {
    EXPECT_GE(out.tip_count, 1) << what << ": a lossy stream of a codec that codes tips has none";
  }
  EXPECT_LE(out.tips, bound) << what << ": tip trajectories";
  return out;
}

}  // namespace motion_test
