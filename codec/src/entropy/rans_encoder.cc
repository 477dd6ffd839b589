#include "entropy/rans_encoder.h"

#include <algorithm>
#include <bit>

#include "stream/byte_writer.h"

namespace motion::entropy {

std::vector<std::uint32_t> rans_frequencies(const std::vector<std::uint64_t>& counts) {
  std::uint64_t total = 0;
  for (std::uint64_t c : counts) total += c;
  std::vector<std::uint32_t> f(counts.size(), 0);
  std::uint64_t sum = 0;
  std::size_t largest = 0;
  for (std::size_t s = 0; s < counts.size(); ++s) {
    if (counts[s] == 0) continue;
    f[s] = static_cast<std::uint32_t>(std::max<std::uint64_t>(1, counts[s] * kRansTotal / total));
    sum += f[s];
    if (counts[s] > counts[largest]) largest = s;
  }
  // The rounding's remainder goes to the most frequent symbol (which holds at
  // least kRansTotal / kRansMaxSymbols = 64 slots, more than the at most 63 the
  // minimum of 1 can add).
  f[largest] =
      static_cast<std::uint32_t>(static_cast<std::int64_t>(f[largest]) + kRansTotal - static_cast<std::int64_t>(sum));
  return f;
}

void RansEncoder::raw(std::uint64_t value, int count) {
  for (int i = 0; i < count; ++i) {
    if (raw_bits_ == 0) raw_.push_back(0);
    raw_.back() = static_cast<std::uint8_t>(raw_.back() | (((value >> i) & 1u) << raw_bits_));
    raw_bits_ = (raw_bits_ + 1) & 7;
  }
}

void RansEncoder::encode(int context, std::int64_t r) {
  const std::uint64_t mag = r < 0 ? 0 - static_cast<std::uint64_t>(r) : static_cast<std::uint64_t>(r);
  int s = kRansEscape;
  if (mag <= static_cast<std::uint64_t>(kRansDirect)) {
    s = rans_direct_symbol(r);
  } else {
    const std::uint64_t v = mag - kRansDirect;  // m + 1, m = |r| - kRansDirect - 1
    const int n = static_cast<int>(std::bit_width(v));
    raw(static_cast<std::uint64_t>(n), kRansLengthBits);
    raw(v, n - 1);
    raw(r < 0 ? 1 : 0, 1);
  }
  symbol(context, s);
}

void RansEncoder::symbol(int context, int s) {
  std::vector<std::uint64_t>& c = counts_[static_cast<std::size_t>(context)];
  if (c.empty()) c.assign(kRansMaxSymbols, 0);
  ++c[static_cast<std::size_t>(s)];
  coded_.push_back(static_cast<std::uint16_t>((context << 6) | s));
}

void RansEncoder::length_residual(int context, std::int64_t r) {
  const std::uint64_t mag = r < 0 ? 0 - static_cast<std::uint64_t>(r) : static_cast<std::uint64_t>(r);
  const int n = static_cast<int>(std::bit_width(mag));
  symbol(context, n);
  if (n == 0) return;
  raw(mag, n - 1);  // the bits below the leading one
  raw(r < 0 ? 1 : 0, 1);
}

std::vector<std::uint8_t> RansEncoder::finish() {
  stream::ByteWriter w;
  std::vector<std::vector<std::uint32_t>> freq(counts_.size());
  std::vector<std::vector<std::uint32_t>> start(counts_.size());
  std::uint64_t tables = 0;
  for (const auto& c : counts_) tables += c.empty() ? 0 : 1;
  w.varint(tables);
  for (std::size_t ctx = 0; ctx < counts_.size(); ++ctx) {
    std::vector<std::uint64_t> c = counts_[ctx];
    if (c.empty()) continue;
    while (c.back() == 0) c.pop_back();
    freq[ctx] = rans_frequencies(c);
    w.varint(ctx);
    w.varint(c.size());
    std::uint32_t cum = 0;
    start[ctx].resize(c.size());
    for (std::size_t s = 0; s < c.size();) {
      if (freq[ctx][s] == 0) {
        std::size_t run = 0;
        while (freq[ctx][s + run] == 0) ++run;
        w.varint(0);
        w.varint(run - 1);
        s += run;
        continue;
      }
      w.varint(freq[ctx][s]);
      start[ctx][s] = cum;
      cum += freq[ctx][s];
      ++s;
    }
  }
  w.varint(raw_.size());
  w.bytes(raw_);
  // Code in reverse: symbol i on state i mod kRansStates.
  std::uint32_t x[kRansStates];
  std::fill(std::begin(x), std::end(x), kRansLower);
  std::vector<std::uint16_t> words;
  for (std::size_t i = coded_.size(); i-- > 0;) {
    const std::size_t ctx = coded_[i] >> 6;
    const std::size_t s = coded_[i] & 63u;
    const std::uint32_t f = freq[ctx][s];
    std::uint32_t& xi = x[i & (kRansStates - 1)];
    // Keep the state below f x 2^20 so that the decoder's state after this
    // symbol stays in [2^16, 2^32).
    if (static_cast<std::uint64_t>(xi) >= (static_cast<std::uint64_t>(f) << (32 - kRansBits))) {
      words.push_back(static_cast<std::uint16_t>(xi & 0xFFFFu));
      xi >>= 16;
    }
    xi = ((xi / f) << kRansBits) + (xi % f) + start[ctx][s];
  }
  w.varint(words.size());
  for (std::uint32_t v : x) w.u32(v);
  for (std::size_t i = words.size(); i-- > 0;) w.u16(words[i]);
  return w.take();
}

}  // namespace motion::entropy
