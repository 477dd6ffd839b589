// libFuzzer target: encode and decode random small clips in every codec and mode.
//
// The input (read with FuzzedDataProvider) chooses a skeleton of 1-8 joints
// (parents, several roots, random channel lists and OFFSETs, optional End
// Sites), 1-300 frames of bounded values (smooth, noisy, constant, rounded to a
// few decimals or not), a codec, a mode and its options. Promises checked:
//   - encode_clip either refuses with an option error (kInvalidArgument,
//     kUnsupported), a step too fine for the values (kStepTooFine, step mode),
//     or returns a stream that decodes;
//   - determinism: encoding the same clip twice gives the same bytes;
//   - the decode has the clip's skeleton, frame count and frame time;
//   - lossless (and any stream whose header says lossless): values bit exact;
//   - max-error: every joint, End Site and virtual point within the header's bound
//     (compare_clips with the header's shell distance);
//   - a frame range decodes to the same rows as the whole clip.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "motion/codec.h"
#include "motion/kinematics.h"
#include "motion/metrics.h"
#include "motion/skeleton.h"

namespace {

using motion::Channel;

double offset_value(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 3)) {
    case 0: return 0.0;
    case 1: return static_cast<double>(in.ConsumeIntegralInRange(-40, 40));
    case 2: return static_cast<double>(in.ConsumeIntegralInRange(-4000, 4000)) / 100.0;
    default: return in.ConsumeFloatingPointInRange(-50.0, 50.0);
  }
}

motion::Skeleton make_skeleton(FuzzedDataProvider& in) {
  motion::Skeleton sk;
  const int joints = in.ConsumeIntegralInRange(1, 8);
  std::vector<int> joint_node;
  for (int j = 0; j < joints; ++j) {
    motion::Node n;
    n.name = "j" + std::to_string(j);
    // A new root now and then; otherwise any earlier joint.
    n.parent = j == 0 || in.ConsumeIntegralInRange(0, 15) == 0 ? -1 : joint_node[in.ConsumeIntegralInRange(0, j - 1)];
    for (int a = 0; a < 3; ++a) n.offset[a] = offset_value(in);
    const int count = in.ConsumeIntegralInRange(0, 6);
    bool used_position[3] = {false, false, false};
    for (int c = 0; c < count; ++c) {
      int ch = in.ConsumeIntegralInRange(0, 5);
      if (ch < 3 && used_position[ch]) ch += 3;  // a position axis appears once per joint
      if (ch < 3) used_position[ch] = true;
      n.channels.push_back(static_cast<Channel>(ch));
    }
    sk.nodes.push_back(n);
    joint_node.push_back(sk.node_count() - 1);
    if (in.ConsumeBool()) {
      motion::Node e;
      e.name = n.name + "_end";
      e.parent = sk.node_count() - 1;
      e.is_end_site = true;
      for (int a = 0; a < 3; ++a) e.offset[a] = offset_value(in);
      sk.nodes.push_back(e);
    }
  }
  sk.finalize();
  return sk;
}

// One channel's signal: a few shapes, bounded, optionally printed to `digits` decimals.
struct Signal {
  int shape = 0;
  double base = 0, amp = 0, freq = 0, noise = 0;
  int digits = -1;
};

double round_to(double v, int digits) {
  if (digits < 0) return v;
  const double scale = std::pow(10.0, digits);
  return std::round(v * scale) / scale;
}

motion::Clip make_clip(FuzzedDataProvider& in) {
  motion::Clip clip;
  clip.skeleton = make_skeleton(in);
  clip.frames =
      in.ConsumeBool() ? in.ConsumeIntegralInRange(1, 40) : in.ConsumeIntegralInRange(1, 300);  // mostly short: speed
  const int rate = in.ConsumeIntegralInRange(0, 3);
  clip.frame_time = rate == 0   ? 1.0 / 30.0
                    : rate == 1 ? 1.0 / 120.0
                    : rate == 2 ? 0.0083333
                                : in.ConsumeFloatingPointInRange(0.001, 1.0);
  clip.position_rule = in.ConsumeBool() ? motion::PositionRule::kAdd : motion::PositionRule::kReplace;
  const int channels = clip.channel_count();
  std::vector<Signal> sig(static_cast<std::size_t>(channels));
  std::vector<bool> rotation(static_cast<std::size_t>(channels), true);
  for (const motion::Node& n : clip.skeleton.nodes) {
    for (std::size_t k = 0; k < n.channels.size(); ++k) {
      rotation[static_cast<std::size_t>(n.first_channel) + k] = motion::is_rotation(n.channels[k]);
    }
  }
  for (int c = 0; c < channels; ++c) {
    Signal& s = sig[static_cast<std::size_t>(c)];
    const double range = rotation[static_cast<std::size_t>(c)] ? 180.0 : 100.0;
    s.shape = in.ConsumeIntegralInRange(0, 3);
    s.base = in.ConsumeFloatingPointInRange(-range, range);
    s.amp = in.ConsumeFloatingPointInRange(0.0, range);
    s.freq = in.ConsumeFloatingPointInRange(0.0, 0.5);
    s.noise = in.ConsumeFloatingPointInRange(0.0, range / 20);
    s.digits = in.ConsumeIntegralInRange(-1, 6);
  }
  // Noise from a small generator seeded by the input (the input is too short to hold every value).
  std::uint64_t state = in.ConsumeIntegral<std::uint64_t>() | 1;
  auto next_noise = [&state] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return static_cast<double>(state >> 11) / 9007199254740992.0 * 2.0 - 1.0;
  };
  clip.values.resize(static_cast<std::size_t>(clip.frames) * static_cast<std::size_t>(channels));
  for (int f = 0; f < clip.frames; ++f) {
    for (int c = 0; c < channels; ++c) {
      const Signal& s = sig[static_cast<std::size_t>(c)];
      const double range = rotation[static_cast<std::size_t>(c)] ? 180.0 : 100.0;
      double v = s.base;
      switch (s.shape) {
        case 0: break;  // constant
        case 1: v += s.amp * std::sin(s.freq * f); break;
        case 2: v += s.amp * std::sin(s.freq * f) + s.noise * next_noise(); break;
        default: v += s.noise * next_noise() * 20; break;  // white noise
      }
      clip.frame(f)[c] = round_to(std::clamp(v, -2 * range, 2 * range), s.digits);
    }
  }
  return clip;
}

motion::EncodeOptions make_options(FuzzedDataProvider& in, const motion::Clip& clip) {
  static const motion::CodecId kCodecs[] = {motion::CodecId::kSpblf, motion::CodecId::kIkbp, motion::CodecId::kFkbc,
                                            motion::CodecId::kIbkf, motion::CodecId::kDwt};
  motion::EncodeOptions o;
  o.codec = kCodecs[in.ConsumeIntegralInRange(0, 4)];
  const int mode = in.ConsumeIntegralInRange(0, 2);
  o.mode = static_cast<motion::CodingMode>(mode);
  if (o.mode == motion::CodingMode::kStep) o.step = std::pow(10.0, in.ConsumeFloatingPointInRange(-3.0, 0.5));
  if (o.mode == motion::CodingMode::kMaxError) {
    o.max_error = in.ConsumeBool() ? 0.0 : std::pow(10.0, in.ConsumeFloatingPointInRange(-3.0, 0.0));
    const int shell = in.ConsumeIntegralInRange(0, 2);
    o.shell = shell == 0 ? -1.0 : shell == 1 ? 0.0 : in.ConsumeFloatingPointInRange(0.0, 5.0);
  }
  const bool wavelet = o.codec == motion::CodecId::kFkbc || o.codec == motion::CodecId::kDwt;
  if (wavelet && in.ConsumeBool()) o.levels = in.ConsumeIntegralInRange(0, 4);
  if (in.ConsumeBool()) {
    const int levels = wavelet ? (o.levels >= 0 ? o.levels : motion::kDefaultWaveletLevels) : 0;
    o.segment = in.ConsumeIntegralInRange(1, 40) << (o.mode == motion::CodingMode::kLossless ? 0 : levels);
  }
  if (o.codec == motion::CodecId::kIkbp && in.ConsumeBool()) o.lambda = in.ConsumeFloatingPointInRange(0.0, 10.0);
  if (o.codec == motion::CodecId::kFkbc && in.ConsumeBool()) {
    o.roi_joints.push_back(
        clip.skeleton.nodes[in.ConsumeIntegralInRange<std::size_t>(0, clip.skeleton.nodes.size() - 1)].name);
    const int a = in.ConsumeIntegralInRange(0, clip.frames - 1);
    o.roi_frames.emplace_back(a, in.ConsumeIntegralInRange(a, clip.frames - 1));
  }
  return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const motion::Clip clip = make_clip(in);
  const motion::EncodeOptions options = make_options(in, clip);

  if (std::getenv("MOTION_FUZZ_VERBOSE")) {  // what an input is, when reproducing one
    std::fprintf(stderr, "clip: %d frames, %d nodes, %d channels, frame time %.17g, rule %d\n", clip.frames,
                 clip.skeleton.node_count(), clip.channel_count(), clip.frame_time,
                 static_cast<int>(clip.position_rule));
    for (const motion::Node& n : clip.skeleton.nodes) {
      std::fprintf(stderr, "  %s parent %d end %d offset %g %g %g channels", n.name.c_str(), n.parent,
                   n.is_end_site ? 1 : 0, n.offset.x(), n.offset.y(), n.offset.z());
      for (Channel ch : n.channels) std::fprintf(stderr, " %s", motion::channel_name(ch));
      std::fprintf(stderr, "\n");
    }
    std::fprintf(stderr,
                 "options: codec %s mode %s step %g max_error %g shell %g segment %d levels %d lambda %g roi %zu/%zu\n",
                 motion::codec_name(options.codec), motion::mode_name(options.mode), options.step, options.max_error,
                 options.shell, options.segment, options.levels, options.lambda, options.roi_joints.size(),
                 options.roi_frames.size());
  }
  motion::StatusOr<std::vector<std::uint8_t>> stream = motion::encode_clip(clip, options);
  if (!stream.ok()) {
    const motion::ErrorCode code = stream.status().code();
    MOTION_FUZZ_CHECK(code == motion::ErrorCode::kInvalidArgument || code == motion::ErrorCode::kUnsupported ||
                          (code == motion::ErrorCode::kStepTooFine && options.mode == motion::CodingMode::kStep),
                      stream.status().message().c_str());
    return 0;
  }
  motion::StatusOr<std::vector<std::uint8_t>> again = motion::encode_clip(clip, options);
  MOTION_FUZZ_CHECK(again.ok() && *again == *stream, "encoding twice gave different results");

  motion::StatusOr<motion::StreamInfo> info = motion::read_stream_info(stream->data(), stream->size());
  MOTION_FUZZ_CHECK(info.ok(), info.status().message().c_str());
  MOTION_FUZZ_CHECK(info->codec == options.codec, "the stream's codec");
  motion::StatusOr<motion::Clip> back = motion::decode_stream(stream->data(), stream->size());
  MOTION_FUZZ_CHECK(back.ok(), back.status().message().c_str());
  MOTION_FUZZ_CHECK(back->skeleton.same_as(clip.skeleton), "the decoded skeleton differs");
  if (back->frames != clip.frames) std::fprintf(stderr, "decoded %d frames of %d\n", back->frames, clip.frames);
  MOTION_FUZZ_CHECK(back->frames == clip.frames, "the decoded frame count differs");
  MOTION_FUZZ_CHECK(back->frame_time == clip.frame_time, "the decoded frame time differs");
  MOTION_FUZZ_CHECK(back->values.size() == clip.values.size(), "the decoded value count differs");

  if (options.mode == motion::CodingMode::kLossless) {
    MOTION_FUZZ_CHECK(info->mode == motion::CodingMode::kLossless, "a lossless encode gave a lossy stream");
  }
  if (info->mode == motion::CodingMode::kLossless && !clip.values.empty()) {
    MOTION_FUZZ_CHECK(std::memcmp(back->values.data(), clip.values.data(), clip.values.size() * sizeof(double)) == 0,
                      "a lossless stream is not bit exact");
  }
  if (options.mode == motion::CodingMode::kMaxError) {
    // The bound and shell asked for, by the rules of motion/codec.h (defaults as
    // fractions of the skeleton height, 1 when it is 0 or not finite), never the
    // values the stream's header reports.
    const double height = motion::skeleton_height(clip);
    const double scale = std::isfinite(height) && height > 0 ? height : 1.0;
    const double bound = options.max_error > 0 ? options.max_error : motion::kDefaultMaxErrorFraction * scale;
    const double shell = options.shell >= 0 ? options.shell : motion::kDefaultShellFraction * scale;
    MOTION_FUZZ_CHECK(info->max_error == bound, "the stream's header reports another bound than the one asked for");
    MOTION_FUZZ_CHECK(info->shell == shell, "the stream's header reports another shell than the one asked for");
    if (info->mode != motion::CodingMode::kLossless) {
      MOTION_FUZZ_CHECK(info->mode == motion::CodingMode::kMaxError, "a max-error encode gave a step stream");
      motion::StatusOr<motion::ErrorReport> err = motion::compare_clips(clip, *back, shell);
      MOTION_FUZZ_CHECK(err.ok(), err.status().message().c_str());
      const double worst = std::max(err->max_position_error, err->max_shell_error);
      if (!(worst <= bound)) {
        std::fprintf(stderr, "max error %.17g (joints %.17g, shell %.17g) over the bound %.17g\n", worst,
                     err->max_position_error, err->max_shell_error, bound);
      }
      MOTION_FUZZ_CHECK(worst <= bound, "a max-error stream is over its bound");
      // The tips a lossy stream codes by position, as decode_trajectory reads them.
      std::vector<motion::Transform> w;
      for (int node = 0; node < clip.skeleton.node_count(); ++node) {
        motion::StatusOr<motion::TrajectoryReads> reads =
            motion::trajectory_reads(stream->data(), stream->size(), node, 0, clip.frames - 1);
        MOTION_FUZZ_CHECK(reads.ok(), reads.status().message().c_str());
        if (!reads->heads_only) continue;
        motion::StatusOr<std::vector<Eigen::Vector3d>> tip =
            motion::decode_trajectory(stream->data(), stream->size(), node, 0, clip.frames - 1);
        MOTION_FUZZ_CHECK(tip.ok(), tip.status().message().c_str());
        MOTION_FUZZ_CHECK(tip->size() == static_cast<std::size_t>(clip.frames), "a tip trajectory's frame count");
        for (int f = 0; f < clip.frames; ++f) {
          motion::world_transforms(clip.skeleton, clip.frame(f), clip.position_rule, &w);
          const double d = ((*tip)[static_cast<std::size_t>(f)] - w[static_cast<std::size_t>(node)].translation).norm();
          if (!(d <= bound)) {
            std::fprintf(stderr, "tip %d frame %d: %.17g over the bound %.17g\n", node, f, d, bound);
          }
          MOTION_FUZZ_CHECK(d <= bound, "a tip trajectory is over the bound");
        }
      }
    }
  }

  // A range decodes to the rows of the whole decode.
  const int from = in.ConsumeIntegralInRange(0, clip.frames - 1);
  const int to = in.ConsumeIntegralInRange(from, clip.frames - 1);
  motion::StatusOr<motion::Clip> part = motion::decode_stream_range(stream->data(), stream->size(), from, to);
  MOTION_FUZZ_CHECK(part.ok(), part.status().message().c_str());
  const std::size_t c = static_cast<std::size_t>(clip.channel_count());
  MOTION_FUZZ_CHECK(part->values.size() == static_cast<std::size_t>(to - from + 1) * c, "a range's value count");
  MOTION_FUZZ_CHECK(
      c == 0 || std::memcmp(part->values.data(), back->frame(from), part->values.size() * sizeof(double)) == 0,
      "a range differs from the whole decode");
  return 0;
}
