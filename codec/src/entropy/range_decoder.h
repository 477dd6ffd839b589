// Internal: the binary range decoder (see range_coder_shared.h).
//
// Reads through a bounds-checked cursor: reading past the end yields zero bytes
// and sets overrun(), which the caller turns into an error naming the offset.
#pragma once

#include <cstddef>
#include <cstdint>

#include "entropy/range_coder_shared.h"

namespace motion::entropy {

class RangeDecoder {
 public:
  RangeDecoder(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {
    // The encoder's first byte is its initial cache (always 0).
    next_byte();
    for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | next_byte();
  }

  int decode_bit(BitModel& m) {
    const std::uint32_t bound = (range_ >> kProbBits) * m.p0;
    int bit;
    if (code_ < bound) {
      range_ = bound;
      bit = 0;
    } else {
      code_ -= bound;
      range_ -= bound;
      bit = 1;
    }
    m.update(bit);
    while (range_ < kTop) {
      range_ <<= 8;
      code_ = (code_ << 8) | next_byte();
    }
    return bit;
  }
  std::uint32_t decode_direct(int count) {
    std::uint32_t v = 0;
    for (int i = 0; i < count; ++i) {
      range_ >>= 1;
      std::uint32_t bit = code_ >= range_ ? 1u : 0u;
      if (bit) code_ -= range_;
      v = (v << 1) | bit;
      while (range_ < kTop) {
        range_ <<= 8;
        code_ = (code_ << 8) | next_byte();
      }
    }
    return v;
  }

  // True when decoding needed bytes beyond the end of the input.
  bool overrun() const { return pos_ > size_; }
  // Bytes consumed so far (may exceed size() after an overrun).
  std::size_t position() const { return pos_; }

 private:
  std::uint32_t next_byte() {
    std::uint32_t b = pos_ < size_ ? data_[pos_] : 0u;
    ++pos_;
    return b;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu;
  std::uint32_t code_ = 0;
};

}  // namespace motion::entropy
