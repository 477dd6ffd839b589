// CRC-32C: the dispatching crc32c (the SSE 4.2 instruction where the CPU has it) and
// the table-driven crc32c_portable agree on every length, alignment and continuation,
// and both give the standard check value; values_checksum is the CRC of each value's
// 8 little-endian bytes in row order, whatever the stride.
#include "stream/crc32c.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "stream/chunk_framing.h"

namespace {

using motion::stream::crc32c;
using motion::stream::crc32c_portable;

TEST(Crc32c, BothPathsGiveTheStandardCheckValue) {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc32c(check, sizeof check), 0xE3069283u);
  EXPECT_EQ(crc32c_portable(check, sizeof check), 0xE3069283u);
  EXPECT_EQ(crc32c(check, 0), 0u);
}

TEST(Crc32c, TheFastPathAgreesWithTheTablesOnEveryLengthAlignmentAndContinuation) {
  std::mt19937 rng(15);
  std::vector<std::uint8_t> buf(1100);
  for (auto& b : buf) b = static_cast<std::uint8_t>(rng());
  for (std::size_t offset = 0; offset < 9; ++offset) {
    for (std::size_t n = 0; n + offset <= 300; ++n) {
      SCOPED_TRACE(testing::Message() << "offset " << offset << ", " << n << " bytes");
      const std::uint8_t* p = buf.data() + offset;
      ASSERT_EQ(crc32c(p, n), crc32c_portable(p, n));
      // Continuing from a CRC: in two parts equals in one.
      const std::size_t cut = n / 3;
      ASSERT_EQ(crc32c(p + cut, n - cut, crc32c(p, cut)), crc32c_portable(p, n));
    }
  }
  EXPECT_EQ(crc32c(buf.data(), buf.size(), 0x12345678u), crc32c_portable(buf.data(), buf.size(), 0x12345678u));
}

// The definition of values_checksum, value by value.
std::uint32_t values_checksum_by_definition(const double* rows, int frames, int channels, int stride) {
  std::uint32_t crc = 0;
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < channels; ++c) {
      const std::uint64_t bits = std::bit_cast<std::uint64_t>(rows[f * stride + c]);
      std::uint8_t bytes[8];
      for (int i = 0; i < 8; ++i) bytes[i] = static_cast<std::uint8_t>(bits >> (8 * i));
      crc = crc32c_portable(bytes, 8, crc);
    }
  }
  return crc;
}

TEST(Crc32c, ValuesChecksumIsTheCrcOfEachValuesLittleEndianBytesInRowOrder) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> u(-400.0, 400.0);
  const int frames = 37;
  const int stride = 11;
  std::vector<double> rows(frames * stride);
  for (double& v : rows) v = u(rng);
  rows[3] = -0.0;
  for (int channels : {1, 5, 11}) {
    SCOPED_TRACE(channels);
    EXPECT_EQ(motion::codecs::values_checksum(rows.data(), frames, channels, stride),
              values_checksum_by_definition(rows.data(), frames, channels, stride));
  }
  // Contiguous rows (stride == channels), and a continuation.
  const std::uint32_t whole = motion::codecs::values_checksum(rows.data(), frames, stride, stride);
  EXPECT_EQ(whole, values_checksum_by_definition(rows.data(), frames, stride, stride));
  const std::uint32_t first = motion::codecs::values_checksum(rows.data(), 10, stride, stride);
  EXPECT_EQ(motion::codecs::values_checksum(rows.data() + 10 * stride, frames - 10, stride, stride, first), whole);
  EXPECT_EQ(motion::codecs::values_checksum(rows.data(), 0, stride, stride), 0u);
}

}  // namespace
