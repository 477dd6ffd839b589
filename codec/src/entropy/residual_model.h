// Internal: adaptive binarisation of signed integer residuals.
//
// A residual r is coded as: zero flag; sign; the bit length n of |r| in unary
// (each position its own adaptive model); the two bits below the leading one
// with models chosen by n; the remaining low bits at probability 1/2. The
// caller chooses which ResidualModel codes each residual (e.g. by channel class
// and by the size of the previous residual), which is the context modelling.
#pragma once

#include <bit>
#include <cstdint>

#include "entropy/range_coder_shared.h"

namespace motion::entropy {

inline constexpr int kMaxResidualBits = 64;

struct ResidualModel {
  BitModel zero;
  BitModel sign;
  BitModel length[kMaxResidualBits];
  BitModel high[kMaxResidualBits + 1][3];  // [n][node of the 2-bit tree], n = 1..64
};

// Magnitude bucket 0..5 of a residual, for choosing the next model.
inline int residual_bucket(std::int64_t r) {
  const std::uint64_t m = r < 0 ? 0 - static_cast<std::uint64_t>(r) : static_cast<std::uint64_t>(r);
  const int n = static_cast<int>(std::bit_width(m));
  return n < 5 ? n : 5;
}
inline constexpr int kResidualBuckets = 6;

}  // namespace motion::entropy
