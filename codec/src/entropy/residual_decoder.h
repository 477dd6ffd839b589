// Internal: decodes one residual with a ResidualModel (see residual_model.h).
#pragma once

#include "entropy/range_decoder.h"
#include "entropy/residual_model.h"

namespace motion::entropy {

inline std::int64_t decode_residual(RangeDecoder& rc, ResidualModel& m) {
  if (rc.decode_bit(m.zero) == 0) return 0;
  const bool negative = rc.decode_bit(m.sign) != 0;
  int n = 1;
  while (n < kMaxResidualBits && rc.decode_bit(m.length[n]) == 1) ++n;
  std::uint64_t mag = 1;
  int rest = n - 1;
  if (rest >= 1) {
    const int b1 = rc.decode_bit(m.high[n][0]);
    mag = (mag << 1) | static_cast<std::uint64_t>(b1);
    --rest;
    if (rest >= 1) {
      mag = (mag << 1) | static_cast<std::uint64_t>(rc.decode_bit(m.high[n][1 + b1]));
      --rest;
    }
  }
  if (rest > 32) {
    mag = (mag << (rest - 32)) | rc.decode_direct(rest - 32);
    rest = 32;
  }
  if (rest > 0) mag = (mag << rest) | rc.decode_direct(rest);
  return negative ? static_cast<std::int64_t>(0 - mag) : static_cast<std::int64_t>(mag);
}

}  // namespace motion::entropy
