// Every identifier written to a motion stream. NEVER RENUMBER: streams written
// today must decode forever. Add new values at the end of an enum.
#pragma once

#include <cstdint>

namespace motion {

// The newest stream format version this reader reads (it reads 1..kFormatVersion).
// Writers write version 1 unless a stream uses a version-2 feature
// (docs/format.md, "Format version 2").
inline constexpr std::uint8_t kFormatVersion = 2;
// The first four bytes of every stream.
inline constexpr std::uint8_t kStreamMagic[4] = {'M', 'O', 'T', 'N'};

// A BVH channel.
enum class Channel : std::uint8_t {
  kXposition = 0,
  kYposition = 1,
  kZposition = 2,
  kXrotation = 3,
  kYrotation = 4,
  kZrotation = 5,
};

// How position channels on a joint combine with its OFFSET (docs/method.md#position-channels).
enum class PositionRule : std::uint8_t {
  kReplace = 0,  // the channel replaces that OFFSET component (MotionBuilder, Blender)
  kAdd = 1,      // the channel is added to OFFSET (three.js)
};

// How a joint's rotation is parametrised in the converted angle format.
enum class AngleKind : std::uint8_t {
  kSwingTwist = 0,  // (theta, phi, psi), radians
  kEuler = 1,       // the joint's rotation channel values, degrees, file order
};

// The codec that wrote a stream.
enum class CodecId : std::uint8_t {
  kSpblf = 1,  // last-frame DPCM on the channel values
  kIkbp = 2,   // inverse-kinematics prediction on the converted angles
  kFkbc = 3,   // wavelet coding with forward-kinematics compensation
  kIbkf = 4,   // key frames + PCHIP interpolation
  kDwt = 5,    // wavelet on the Euler angles
};

// How the coding error is controlled.
enum class CodingMode : std::uint8_t {
  kLossless = 0,  // the decoded values are the parsed doubles, bit exact
  kStep = 1,      // a base quantisation step
  kMaxError = 2,  // a guaranteed bound on every joint and virtual point position
};

// How a lossless channel's values map to integers (per channel, per segment).
enum class DecimalMode : std::uint8_t {
  kFixed = 0,     // n = v * 10^k with one k for the channel
  kRelative = 1,  // n = v * 10^(P - 1 - floor(log10 |v|)): P significant digits
};

}  // namespace motion
