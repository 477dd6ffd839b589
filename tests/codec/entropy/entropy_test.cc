// The range coder and the residual binarisation: exact round trips, rate
// against the zeroth-order entropy, and overrun detection.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "entropy/range_decoder.h"
#include "entropy/range_encoder.h"
#include "entropy/residual_decoder.h"
#include "entropy/residual_encoder.h"
#include "entropy/symbol_entropy.h"
#include "laplacian.h"

namespace motion::entropy {
namespace {

std::vector<std::uint8_t> encode_all(const std::vector<std::int64_t>& v) {
  RangeEncoder enc;
  ResidualModel m[kResidualBuckets];
  int bucket = 0;
  for (std::int64_t x : v) {
    encode_residual(enc, m[bucket], x);
    bucket = residual_bucket(x);
  }
  return enc.finish();
}

std::vector<std::int64_t> decode_all(const std::vector<std::uint8_t>& bytes, std::size_t n, bool* overrun) {
  RangeDecoder dec(bytes.data(), bytes.size());
  ResidualModel m[kResidualBuckets];
  int bucket = 0;
  std::vector<std::int64_t> v(n);
  for (auto& x : v) {
    x = decode_residual(dec, m[bucket]);
    bucket = residual_bucket(x);
  }
  *overrun = dec.overrun();
  return v;
}

TEST(RangeCoder, BitsRoundTripWithSkewedAndDirectBits) {
  std::mt19937 rng(7);
  std::vector<int> bits(100000);
  std::vector<std::uint32_t> direct(100000);
  for (std::size_t i = 0; i < bits.size(); ++i) {
    bits[i] = (rng() % 100) < 3 ? 1 : 0;
    direct[i] = static_cast<std::uint32_t>(rng());
  }
  RangeEncoder enc;
  BitModel m;
  for (std::size_t i = 0; i < bits.size(); ++i) {
    enc.encode_bit(m, bits[i]);
    enc.encode_direct(direct[i] & 0x1FFFu, 13);
  }
  std::vector<std::uint8_t> out = enc.finish();
  RangeDecoder dec(out.data(), out.size());
  BitModel md;
  for (std::size_t i = 0; i < bits.size(); ++i) {
    ASSERT_EQ(dec.decode_bit(md), bits[i]) << i;
    ASSERT_EQ(dec.decode_direct(13), direct[i] & 0x1FFFu) << i;
  }
  EXPECT_FALSE(dec.overrun());
  EXPECT_LE(dec.position(), out.size());
}

TEST(ResidualCoder, ExtremeValuesRoundTrip) {
  std::vector<std::int64_t> v = {0,
                                 1,
                                 -1,
                                 2,
                                 -2,
                                 3,
                                 1000,
                                 -1000,
                                 std::numeric_limits<std::int64_t>::max(),
                                 std::numeric_limits<std::int64_t>::min(),
                                 std::int64_t{1} << 32,
                                 -(std::int64_t{1} << 33) + 1,
                                 0,
                                 0,
                                 7};
  bool overrun = true;
  EXPECT_EQ(decode_all(encode_all(v), v.size(), &overrun), v);
  EXPECT_FALSE(overrun);
}

TEST(ResidualCoder, RateWithinThreePercentOfZerothOrderEntropy) {
  for (double scale : {0.3, 2.0, 20.0, 500.0}) {
    std::vector<std::int64_t> v = laplacian(200000, scale, 11);
    std::vector<std::uint8_t> bytes = encode_all(v);
    const double coded = 8.0 * static_cast<double>(bytes.size());
    const double h = zeroth_order_entropy_bits(v);
    EXPECT_LE(coded, 1.03 * h) << "scale " << scale << ": coded " << coded << " bits, entropy " << h;
    bool overrun = true;
    ASSERT_EQ(decode_all(bytes, v.size(), &overrun), v);
    EXPECT_FALSE(overrun);
  }
}

TEST(ResidualCoder, TruncatedStreamIsDetected) {
  std::vector<std::int64_t> v = laplacian(5000, 50.0, 3);
  std::vector<std::uint8_t> bytes = encode_all(v);
  bytes.resize(bytes.size() / 2);
  bool overrun = false;
  decode_all(bytes, v.size(), &overrun);
  EXPECT_TRUE(overrun);
}

TEST(SymbolEntropy, MatchesHandComputedValue) {
  // Two symbols, 1:3 -> H = 0.811278 bits per symbol.
  std::vector<std::int64_t> v = {5, 7, 7, 7};
  EXPECT_NEAR(zeroth_order_entropy_bits(v), 4 * 0.8112781244591328, 1e-12);
}

}  // namespace
}  // namespace motion::entropy
