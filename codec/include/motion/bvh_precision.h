// How many decimals BVH output gives a clip's values, and the rule that picks
// them for a decoded stream (docs/bvh.md, "Precision of the output").
//
//   motion::BvhPrecision p = motion::stream_precision(info, clip);   // or fixed_precision(4)
//   std::string text = motion::format_bvh(clip, p);
//
// A lossless stream (or a clip read from BVH) prints exactly: each value in the
// shortest form that parses back to the same double. A lossy stream is only
// good to its bound E, so its values print with the fewest decimals that keep
// the extra error rounding adds to any joint, End Site or shell point below
// kPrintErrorFraction x E, worst case, by forward kinematics.
#pragma once

#include <string>

#include "motion/codec.h"
#include "motion/skeleton.h"
#include "motion/status.h"

namespace motion {

// Decimals after the point; kExactDecimals = the shortest round-trip form.
inline constexpr int kExactDecimals = -1;
// The most decimals asked for; more are printed exactly.
inline constexpr int kMaxPrintDecimals = 15;
// The share of a stream's bound rounding may add, half to position channels,
// half to rotation channels.
inline constexpr double kPrintErrorFraction = 0.1;

struct BvhPrecision {
  int position_decimals = kExactDecimals;  // Xposition, Yposition, Zposition
  int rotation_decimals = kExactDecimals;  // the rotation channels (degrees)
  bool exact() const { return position_decimals < 0 && rotation_decimals < 0; }
};

// `decimals` (0..kMaxPrintDecimals) for every channel.
BvhPrecision fixed_precision(int decimals);

// The fewest decimals for which rounding every value of `clip` to them moves
// no joint, End Site or point at distance `shell` from a joint by more than
// `fraction` x `bound` (the rule of docs/bvh.md). bound <= 0: exact.
BvhPrecision precision_for_bound(const Clip& clip, double bound, double shell, double fraction = kPrintErrorFraction);

// The precision for `clip` decoded from a stream described by `info`: exact
// for a lossless stream, precision_for_bound with the stream's bound and shell
// for a max-error stream, and with its base step as the bound for a step one.
BvhPrecision stream_precision(const StreamInfo& info, const Clip& clip);

// BVH text as format_bvh (motion/bvh.h) writes it, the values at `precision`
// (the hierarchy's offsets and the frame time always exact). Fixed decimals
// lose their trailing zeros ("1.5", not "1.5000"; "0", never "-0").
std::string format_bvh(const Clip& clip, const BvhPrecision& precision);

// Writes format_bvh(clip, precision) to a file (kIo on failure).
Status write_bvh_file(const Clip& clip, const std::string& path, const BvhPrecision& precision);

}  // namespace motion
