// Internal: the static-table interleaved rANS decoder (coder 1, docs/format.md 15.2).
//
// open() reads and checks a chunk's table description, raw-bit section and
// states before any symbol is decoded; decode() then returns one residual per
// call; finish() checks that the data ended where the encoder ended it.
// decode() never reads outside the chunk: a bad symbol, an exhausted word or
// raw-bit section sets a flag that finish() (or the caller, via failed())
// turns into an error naming the offset.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "entropy/rans_shared.h"
#include "motion/status.h"

namespace motion::entropy {

// One context's decoding table: the symbol of each of the 4096 slots, and
// each symbol's frequency and first slot. Slot symbol kRansInvalid marks a
// context the chunk has no table for.
struct RansDecodeTable {
  static constexpr int kSymbols = 64;
  std::uint8_t symbol[kRansTotal];
  std::uint16_t freq[kSymbols];
  std::uint16_t start[kSymbols];
};
inline constexpr int kRansInvalid = RansDecodeTable::kSymbols - 1;

class RansDecoder {
 public:
  // Reads the coder-1 data of `size` bytes at `data` (`base`: its stream
  // offset) for a codec with `contexts` contexts (at most kRansMaxContexts)
  // and tables of at most `alphabet` symbols (kRansAlphabet: wavelet chunks;
  // kRansLengthAlphabet: lossless channel chunks), or, given `limits`, of at
  // most limits[c] symbols in context c. Refuses a crafted description before
  // anything is decoded.
  Status open(const std::uint8_t* data, std::size_t size, std::size_t base, int contexts, int alphabet = kRansAlphabet,
              const std::uint8_t* limits = nullptr);

  // One residual of the wavelet alphabet (kRansAlphabet, escapes included).
  std::int64_t decode(int context) {
    const int s = step(context);
    if (s < kRansEscape) return kValue[s];
    return escape(s);
  }

  // One symbol of `context` (lossless chunks, alphabet kRansLengthAlphabet);
  // kRansInvalid (and failed()) in a context without a table.
  int symbol(int context) {
    const int s = step(context);
    if (s == kRansInvalid) no_table();
    return s;
  }
  // A residual of the length alphabet: symbol n, then n - 1 raw bits and a sign bit.
  std::int64_t length_residual(int context) {
    const int n = symbol(context);
    if (n == 0 || n == kRansInvalid) return 0;
    const std::uint64_t mag = (std::uint64_t{1} << (n - 1)) | raw_bits(n - 1);
    return raw_bits(1) != 0 ? static_cast<std::int64_t>(0 - mag) : static_cast<std::int64_t>(mag);
  }
  // `count` (0..64) bits of the raw-bit section, least significant first.
  std::uint64_t raw_bits(int count) {
    if (count > bits_) return raw_slow(count);
    const std::uint64_t v = count == 64 ? buffer_ : buffer_ & ((std::uint64_t{1} << count) - 1u);
    buffer_ = count == 64 ? 0 : buffer_ >> count;
    bits_ -= count;
    return v;
  }

  // True once a decode met something the encoder cannot have written.
  bool failed() const { return failed_; }
  // Checks the end: no failure, every state back at its start, every word and raw bit read.
  Status finish() const;

 private:
  static constexpr std::array<std::int8_t, kRansAlphabet> kValue = [] {
    std::array<std::int8_t, kRansAlphabet> v{};
    for (int k = 1; k <= kRansDirect; ++k) {
      v[static_cast<std::size_t>(2 * k - 1)] = static_cast<std::int8_t>(k);
      v[static_cast<std::size_t>(2 * k)] = static_cast<std::int8_t>(-k);
    }
    return v;
  }();

  // Decodes the next symbol of `context` on the next state (kRansInvalid
  // without a table: the state stays as it is).
  int step(int context) {
    const RansDecodeTable& t = *table_[static_cast<std::size_t>(context)];
    std::uint32_t& x = state_[next_];
    next_ = (next_ + 1) & (kRansStates - 1);
    const std::uint32_t slot = x & (kRansTotal - 1);
    const int s = t.symbol[slot];
    x = static_cast<std::uint32_t>(t.freq[s]) * (x >> kRansBits) + slot - t.start[s];
    refill(x);
    return s;
  }
  // Renormalises x when it fell below 2^16, without a data-dependent branch
  // (whether a state needs a word is as unpredictable as the data).
  void refill(std::uint32_t& x) {
    const bool have = word_end_ - word_ >= 2;  // false only at the end of corrupt data
    const std::uint32_t w =
        have ? static_cast<std::uint32_t>(word_[0]) | (static_cast<std::uint32_t>(word_[1]) << 8) : 0u;
    const bool need = x < kRansLower;
    x = need ? (x << 16) | w : x;
    word_ += (need && have) ? 2 : 0;
    if (need && !have) {
      failed_ = true;
      what_ = "the rANS words end early";
    }
  }
  std::int64_t escape(int s);
  void no_table();
  // raw_bits() when the buffer holds fewer than `count` bits: refills it.
  std::uint64_t raw_slow(int count);

  std::vector<RansDecodeTable> tables_;
  std::vector<const RansDecodeTable*> table_;  // per context
  std::uint32_t state_[kRansStates] = {};
  unsigned next_ = 0;
  const std::uint8_t* word_ = nullptr;
  const std::uint8_t* word_end_ = nullptr;
  const std::uint8_t* raw_ = nullptr;
  std::size_t raw_size_ = 0;
  std::size_t raw_byte_ = 0;  // the next raw byte not yet in buffer_
  std::uint64_t buffer_ = 0;  // raw bits read ahead, the next one in bit 0
  int bits_ = 0;              // how many buffer_ holds
  std::size_t words_at_ = 0;  // stream offsets, for messages
  std::size_t raw_at_ = 0;
  bool failed_ = false;
  const char* what_ = "";
};

}  // namespace motion::entropy
