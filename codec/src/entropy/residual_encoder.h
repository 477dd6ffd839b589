// Internal: codes one residual with a ResidualModel (see residual_model.h).
#pragma once

#include "core/encoder_side.h"
#include "entropy/range_encoder.h"
#include "entropy/residual_model.h"

namespace motion::entropy {

inline void encode_residual(RangeEncoder& rc, ResidualModel& m, std::int64_t r) {
  if (r == 0) {
    rc.encode_bit(m.zero, 0);
    return;
  }
  rc.encode_bit(m.zero, 1);
  rc.encode_bit(m.sign, r < 0 ? 1 : 0);
  const std::uint64_t mag = r < 0 ? 0 - static_cast<std::uint64_t>(r) : static_cast<std::uint64_t>(r);
  const int n = static_cast<int>(std::bit_width(mag));  // 1..64
  for (int i = 1; i < n; ++i) rc.encode_bit(m.length[i], 1);
  if (n < kMaxResidualBits) rc.encode_bit(m.length[n], 0);
  int rest = n - 1;  // bits below the leading one
  if (rest >= 1) {
    const int b1 = static_cast<int>((mag >> (rest - 1)) & 1u);
    rc.encode_bit(m.high[n][0], b1);
    --rest;
    if (rest >= 1) {
      const int b2 = static_cast<int>((mag >> (rest - 1)) & 1u);
      rc.encode_bit(m.high[n][1 + b1], b2);
      --rest;
    }
  }
  if (rest > 32) {
    rc.encode_direct(static_cast<std::uint32_t>(mag >> 32) & ((1u << (rest - 32)) - 1u), rest - 32);
    rest = 32;
  }
  if (rest > 0) rc.encode_direct(static_cast<std::uint32_t>(mag & ((std::uint64_t{1} << rest) - 1u)), rest);
}

}  // namespace motion::entropy
