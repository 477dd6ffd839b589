// Coder 1, the static-table interleaved rANS coder (docs/format.md 15.2):
// exact round trips on Laplacian and degenerate distributions, its rate
// against the zeroth-order entropy, and every refusal of a crafted table
// description or coded data, each naming a stream offset.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "entropy/rans_decoder.h"
#include "entropy/rans_encoder.h"
#include "entropy/symbol_entropy.h"
#include "laplacian.h"
#include "stream/byte_writer.h"

namespace motion::entropy {
namespace {

constexpr int kContexts = 6;
constexpr std::size_t kBase = 1000;  // the data's pretend stream offset

// Context of value i: i mod kContexts (the decoder reproduces it).
std::vector<std::uint8_t> encode_all(const std::vector<std::int64_t>& v) {
  RansEncoder enc(kContexts);
  for (std::size_t i = 0; i < v.size(); ++i) enc.encode(static_cast<int>(i % kContexts), v[i]);
  return enc.finish();
}

// Decodes n values; the status of open, the decode or finish.
Status decode_all(const std::vector<std::uint8_t>& bytes, std::size_t n, std::vector<std::int64_t>* out) {
  RansDecoder dec;
  MOTION_RETURN_IF_ERROR(dec.open(bytes.data(), bytes.size(), kBase, kContexts));
  out->assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) (*out)[i] = dec.decode(static_cast<int>(i % kContexts));
  return dec.finish();
}

void expect_round_trip(const std::vector<std::int64_t>& v) {
  const std::vector<std::uint8_t> bytes = encode_all(v);
  std::vector<std::int64_t> back;
  const Status s = decode_all(bytes, v.size(), &back);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(back, v);
}

TEST(Rans, LaplacianResidualsRoundTripExactly) {
  for (double scale : {0.3, 1.0, 4.0, 20.0, 300.0}) {
    SCOPED_TRACE(scale);
    expect_round_trip(laplacian(20011, scale, 7));
  }
}

TEST(Rans, EscapedMagnitudesRoundTripUpTo2To62) {
  std::vector<std::int64_t> v = {15,
                                 -15,
                                 16,
                                 -29,
                                 1000,
                                 -123456789,
                                 std::int64_t{1} << 50,
                                 -(std::int64_t{1} << 50),
                                 (std::int64_t{1} << 62) + 13,
                                 -((std::int64_t{1} << 62) + 13)};
  const std::vector<std::int64_t> noise = laplacian(101, 2.0, 3);
  v.insert(v.end(), noise.begin(), noise.end());
  expect_round_trip(v);
}

TEST(Rans, DegenerateDistributionsRoundTrip) {
  expect_round_trip({});
  expect_round_trip({0});
  expect_round_trip({-14});
  expect_round_trip(std::vector<std::int64_t>(50000, 0));  // one symbol of frequency 4096 per context
  expect_round_trip(std::vector<std::int64_t>(777, 99));   // every value escaped
  std::vector<std::int64_t> rare(40000, 0);
  rare[12345] = 3;  // a symbol of count 1 among 40000 still gets a slot
  expect_round_trip(rare);
}

TEST(Rans, RateIsNearTheZerothOrderEntropyOfEachContext) {
  const std::vector<std::int64_t> v = laplacian(60000, 2.0, 11);
  std::vector<std::int64_t> per[kContexts];
  for (std::size_t i = 0; i < v.size(); ++i) per[i % kContexts].push_back(v[i]);
  double bits = 0;
  for (const auto& p : per) bits += zeroth_order_entropy_bits(p);
  const double coded = 8.0 * static_cast<double>(encode_all(v).size());
  EXPECT_LT(coded, bits * 1.02 + 2000) << coded << " bits for an entropy of " << bits;
  EXPECT_GT(coded, bits * 0.98);
}

TEST(Rans, FrequenciesSumTo4096AndKeepEverySymbolThatOccurs) {
  const std::vector<std::vector<std::uint64_t>> cases = {
      {1},
      {5, 0, 0, 1},
      {1000000, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1},
      {3, 3, 3},
      {4096, 4096}};
  for (const auto& c : cases) {
    const std::vector<std::uint32_t> f = rans_frequencies(c);
    std::uint64_t sum = 0;
    for (std::size_t s = 0; s < c.size(); ++s) {
      EXPECT_EQ(f[s] > 0, c[s] > 0);
      sum += f[s];
    }
    EXPECT_EQ(sum, kRansTotal);
  }
}

// A coder-1 data block with the given description bytes, no raw bits, no
// words and states at their start (so that zero symbols decode cleanly).
std::vector<std::uint8_t> with_description(const std::vector<std::uint64_t>& description) {
  stream::ByteWriter w;
  for (std::uint64_t v : description) w.varint(v);
  w.varint(0);  // raw bytes
  w.varint(0);  // words
  for (int i = 0; i < kRansStates; ++i) w.u32(kRansLower);
  return w.take();
}

// The message names a stream offset within the data (kBase .. kBase + size) and says `what`.
bool names_offset(const std::string& m, std::size_t size, const std::string& what) {
  const std::string prefix = "stream offset ";
  if (m.rfind(prefix, 0) != 0 || m.find(what) == std::string::npos) return false;
  const std::size_t at = std::stoul(m.substr(prefix.size()));
  return at >= kBase && at <= kBase + size;
}

// open() refuses `bytes` with kCorrupt or kTruncated, naming an offset in the data and saying `what`.
::testing::AssertionResult refused(const std::vector<std::uint8_t>& bytes, const std::string& what) {
  RansDecoder dec;
  const Status s = dec.open(bytes.data(), bytes.size(), kBase, kContexts);
  if (s.ok()) return ::testing::AssertionFailure() << "accepted";
  if (!names_offset(s.message(), bytes.size(), what)) return ::testing::AssertionFailure() << s.message();
  return ::testing::AssertionSuccess();
}

TEST(RansRefuses, AWellFormedDescriptionIsAccepted) {
  // Two tables: context 1 {0: 4096}; context 4 {0: 2048, 1: 0, 2: 0, 3: 2048}.
  const std::vector<std::uint8_t> ok = with_description({2, 1, 1, 4096, 4, 4, 2048, 0, 1, 2048});
  RansDecoder dec;
  EXPECT_TRUE(dec.open(ok.data(), ok.size(), kBase, kContexts).ok());
  EXPECT_TRUE(dec.finish().ok());
}

TEST(RansRefuses, ASumOtherThan4096) {
  EXPECT_TRUE(refused(with_description({1, 0, 2, 2048, 2047}), "sum to 4095, not 4096"));
  EXPECT_TRUE(refused(with_description({1, 0, 2, 4096, 1}), "sum to 4097, not 4096"));
  EXPECT_TRUE(refused(with_description({1, 0, 1, 5000}), "frequency 5000 exceeds 4096"));
}

TEST(RansRefuses, ATableForAContextTheCodecDoesNotUse) {
  EXPECT_TRUE(refused(with_description({1, kContexts, 1, 4096}), "context 6, which the codec does not use"));
  EXPECT_TRUE(refused(with_description({kContexts + 1}), "7 tables for a codec of 6 contexts"));
  EXPECT_TRUE(refused(with_description({2, 3, 1, 4096, 3, 1, 4096}), "out of order or repeated"));
}

TEST(RansRefuses, ASymbolCountBeyondTheAlphabet) {
  EXPECT_TRUE(refused(with_description({1, 0, kRansAlphabet + 1, 4096}), "symbol count 31 is outside 1..30"));
  EXPECT_TRUE(refused(with_description({1, 0, 0}), "symbol count 0"));
}

TEST(RansRefuses, AZeroFrequencyLastSymbol) {
  // Symbols 0..2 with a zero run covering symbols 1 and 2: the count names a symbol that never occurs.
  EXPECT_TRUE(refused(with_description({1, 0, 3, 4096, 0, 1}), "zero-frequency run reaches symbol 2"));
  EXPECT_TRUE(refused(with_description({1, 0, 1, 0, 0}), "zero-frequency run reaches symbol 0"));
}

TEST(RansRefuses, ADescriptionLongerThanTheChunk) {
  std::vector<std::uint8_t> full = with_description({1, 0, 3, 1000, 1000, 2096});
  for (std::size_t cut : {std::size_t{1}, std::size_t{4}, full.size() - 1}) {
    SCOPED_TRACE(cut);
    const std::vector<std::uint8_t> part(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut));
    EXPECT_TRUE(refused(part, "truncated"));
  }
  stream::ByteWriter w;
  w.varint(0);
  w.varint(50);  // 50 raw bytes claimed, none present
  EXPECT_TRUE(refused(w.take(), "exceeds the limit"));
}

TEST(RansRefuses, AStateBelowItsRange) {
  stream::ByteWriter w;
  w.varint(0);
  w.varint(0);
  w.varint(0);
  w.u32(kRansLower);
  w.u32(kRansLower - 1);
  w.u32(kRansLower);
  w.u32(kRansLower);
  EXPECT_TRUE(refused(w.take(), "a rANS state below 2^16"));
}

// Decoding refusals: finish() names the failure.
::testing::AssertionResult fails_to_decode(const std::vector<std::uint8_t>& bytes, std::size_t n,
                                           const std::string& what) {
  std::vector<std::int64_t> out;
  const Status s = decode_all(bytes, n, &out);
  if (s.ok()) return ::testing::AssertionFailure() << "decoded";
  if (s.code() != ErrorCode::kCorrupt || !names_offset(s.message(), bytes.size(), what))
    return ::testing::AssertionFailure() << s.message();
  return ::testing::AssertionSuccess();
}

TEST(RansRefuses, ASymbolInAContextWithoutATable) {
  // A table for context 0 only: value 1 is in context 1.
  EXPECT_TRUE(fails_to_decode(with_description({1, 0, 1, 4096}), 2, "no table for"));
}

TEST(RansRefuses, DataThatEndsEarlyOrLate) {
  const std::vector<std::int64_t> v = laplacian(5000, 3.0, 5);
  const std::vector<std::uint8_t> bytes = encode_all(v);
  EXPECT_TRUE(fails_to_decode(bytes, v.size() + 3000, "the rANS words end early"));  // more symbols than coded
  EXPECT_TRUE(fails_to_decode(bytes, v.size() - 1000, "the rANS states do not end where the encoder started them"));
  std::vector<std::uint8_t> flipped = bytes;
  flipped[flipped.size() - 7] ^= 0x10;  // a word near the end
  std::vector<std::int64_t> out;
  const Status s = decode_all(flipped, v.size(), &out);
  EXPECT_TRUE(!s.ok() || out != v);
  EXPECT_FALSE(s.ok()) << "a flipped word went unnoticed by the end check";
}

TEST(RansRefuses, AnEscapeWithoutItsRawBits) {
  const std::vector<std::uint8_t> bytes = encode_all({1000});
  // Drop the raw-bit section: the description is {1, 0, 30, 0, 28, 4096}; then raw size.
  stream::ByteWriter w;
  for (std::uint64_t d : {1, 0, 30, 0, 28, 4096}) w.varint(d);
  w.varint(0);
  const std::vector<std::uint8_t> head = w.take();
  ASSERT_EQ(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(head.size() - 1)),
            std::vector<std::uint8_t>(head.begin(), head.end() - 1));
  std::vector<std::uint8_t> cut = head;
  const std::size_t raw_size = bytes[head.size() - 1];
  cut.insert(cut.end(), bytes.begin() + static_cast<std::ptrdiff_t>(head.size() + raw_size), bytes.end());
  EXPECT_TRUE(fails_to_decode(cut, 1, "raw-bit section ends early"));
}

}  // namespace
}  // namespace motion::entropy
