// Internal: a bounds-checked little-endian reader whose errors name the byte offset.
//
// Every read checks the remaining size first; the first failure is kept and
// later reads return zeros, so a parser may read a group of fields and check
// status() once.
#pragma once

#include <bit>
#include <cstdint>
#include <string>

#include "motion/status.h"

namespace motion::stream {

class ByteReader {
 public:
  // `base` is the offset of data[0] within the whole stream (for messages).
  ByteReader(const std::uint8_t* data, std::size_t size, std::size_t base = 0)
      : data_(data), size_(size), base_(base) {}

  std::uint8_t u8() { return static_cast<std::uint8_t>(fixed(1, "a byte")); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(fixed(2, "a 16-bit field")); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(fixed(4, "a 32-bit field")); }
  std::uint64_t u64() { return fixed(8, "a 64-bit field"); }
  double f64() { return std::bit_cast<double>(fixed(8, "a double")); }
  float f32() { return std::bit_cast<float>(static_cast<std::uint32_t>(fixed(4, "a float"))); }
  std::uint64_t varint() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (!need(1, "a varint")) return 0;
      std::uint8_t b = data_[pos_++];
      v |= static_cast<std::uint64_t>(b & 0x7F) << shift;
      if ((b & 0x80) == 0) {
        if (shift == 63 && b > 1) break;
        return v;
      }
    }
    fail("a varint longer than 64 bits");
    return 0;
  }
  std::int64_t svarint() {
    std::uint64_t u = varint();
    return static_cast<std::int64_t>((u >> 1) ^ (0 - (u & 1)));
  }
  // A varint that must be <= limit (a count that sizes an allocation later).
  std::uint64_t count(std::uint64_t limit, const char* what) {
    std::size_t at = pos_;
    std::uint64_t v = varint();
    if (ok() && v > limit) {
      error_ = Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(base_ + at) + ": " + what + " " +
                                               std::to_string(v) + " exceeds the limit " + std::to_string(limit));
    }
    return ok() ? v : 0;
  }
  std::string string(std::size_t limit) {
    std::uint64_t n = count(limit, "string length");
    if (!need(static_cast<std::size_t>(n), "a string")) return {};
    std::string s(reinterpret_cast<const char*>(data_ + pos_), static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  // Skips n bytes, returning a pointer to them (nullptr on failure).
  const std::uint8_t* skip(std::size_t n, const char* what) {
    if (!need(n, what)) return nullptr;
    const std::uint8_t* p = data_ + pos_;
    pos_ += n;
    return p;
  }

  bool ok() const { return error_.ok(); }
  const Status& status() const { return error_; }
  std::size_t pos() const { return pos_; }
  std::size_t offset() const { return base_ + pos_; }  // in the whole stream
  std::size_t remaining() const { return size_ - pos_; }
  // Records an error at the current offset (the first error wins).
  void fail(const std::string& what) {
    if (ok()) error_ = Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(offset()) + ": " + what);
  }

 private:
  bool need(std::size_t n, const char* what) {
    if (!ok()) return false;
    if (size_ - pos_ < n) {
      error_ =
          Status(ErrorCode::kTruncated, "stream offset " + std::to_string(offset()) + ": truncated: expected " +
                                            std::string(what) + ", " + std::to_string(size_ - pos_) + " bytes left");
      return false;
    }
    return true;
  }
  std::uint64_t fixed(int n, const char* what) {
    if (!need(static_cast<std::size_t>(n), what)) return 0;
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(data_[pos_ + static_cast<std::size_t>(i)]) << (8 * i);
    pos_ += static_cast<std::size_t>(n);
    return v;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t base_;
  std::size_t pos_ = 0;
  Status error_;
};

}  // namespace motion::stream
