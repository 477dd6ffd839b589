// Internal: the binary range encoder (see range_coder_shared.h).
#pragma once

#include <cstdint>
#include <vector>

#include "core/encoder_side.h"
#include "entropy/range_coder_shared.h"

namespace motion::entropy {

class RangeEncoder {
 public:
  // Codes `bit` (0 or 1) with the adaptive model `m`, then adapts `m`.
  void encode_bit(BitModel& m, int bit) {
    const std::uint32_t bound = (range_ >> kProbBits) * m.p0;
    if (bit == 0) {
      range_ = bound;
    } else {
      low_ += bound;
      range_ -= bound;
    }
    m.update(bit);
    while (range_ < kTop) {
      range_ <<= 8;
      shift_low();
    }
  }
  // Codes the low `count` bits of `value` (count <= 32) with probability 1/2 each, MSB first.
  void encode_direct(std::uint32_t value, int count) {
    for (int i = count - 1; i >= 0; --i) {
      range_ >>= 1;
      if ((value >> i) & 1u) low_ += range_;
      while (range_ < kTop) {
        range_ <<= 8;
        shift_low();
      }
    }
  }
  // Flushes and returns the coded bytes; the encoder is then spent.
  std::vector<std::uint8_t> finish() {
    for (int i = 0; i < 5; ++i) shift_low();
    return std::move(out_);
  }

 private:
  void shift_low() {
    if (static_cast<std::uint32_t>(low_) < 0xFF000000u || (low_ >> 32) != 0) {
      const std::uint8_t carry = static_cast<std::uint8_t>(low_ >> 32);
      out_.push_back(static_cast<std::uint8_t>(cache_ + carry));
      for (; pending_ff_ > 0; --pending_ff_) out_.push_back(static_cast<std::uint8_t>(0xFF + carry));
      cache_ = static_cast<std::uint8_t>(low_ >> 24);
    } else {
      ++pending_ff_;
    }
    low_ = (low_ & 0x00FFFFFFu) << 8;
  }

  std::uint64_t low_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu;
  std::uint8_t cache_ = 0;  // the first byte written is this initial 0
  std::uint64_t pending_ff_ = 0;
  std::vector<std::uint8_t> out_;
};

}  // namespace motion::entropy
