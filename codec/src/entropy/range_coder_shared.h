// Internal: what the binary range encoder and decoder share.
//
// An LZMA-style binary arithmetic (range) coder: 32-bit range, adaptive bit
// probabilities of kProbBits bits updated by a shift of kMoveBits. The encoder
// propagates carries through a cached byte, so the output is a plain byte
// string that the decoder reads MSB first.
#pragma once

#include <cstdint>

namespace motion::entropy {

inline constexpr int kProbBits = 12;
inline constexpr std::uint32_t kProbOne = 1u << kProbBits;
inline constexpr int kMoveBits = 5;
inline constexpr std::uint32_t kTop = 1u << 24;

// The adaptive probability that the next bit is 0, in units of 1/kProbOne.
struct BitModel {
  std::uint16_t p0 = kProbOne / 2;

  void update(int bit) {
    if (bit) {
      p0 = static_cast<std::uint16_t>(p0 - (p0 >> kMoveBits));
    } else {
      p0 = static_cast<std::uint16_t>(p0 + ((kProbOne - p0) >> kMoveBits));
    }
  }
};

}  // namespace motion::entropy
