// Internal: the static-table interleaved rANS encoder (coder 1, docs/format.md 15.2).
//
// encode() records each residual with its context; finish() builds one table
// per context used from the counts, writes the table description, the raw
// bits of escaped magnitudes and the states and words (coding the symbols in
// reverse, so that the decoder reads forward).
#pragma once

#include <cstdint>
#include <vector>

#include "core/encoder_side.h"
#include "entropy/rans_shared.h"

namespace motion::entropy {

// Frequencies summing to kRansTotal for the counts of symbols 0..n-1 (n =
// counts.size(), the last count non-zero): each symbol that occurs gets at
// least 1.
std::vector<std::uint32_t> rans_frequencies(const std::vector<std::uint64_t>& counts);

class RansEncoder {
 public:
  explicit RansEncoder(int contexts) : counts_(static_cast<std::size_t>(contexts)) {}

  // Records residual r (|r| < 2^62) in `context` (0..contexts - 1), in the
  // wavelet alphabet (kRansAlphabet).
  void encode(int context, std::int64_t r);
  // Records symbol s (0..kRansMaxSymbols - 1) in `context`.
  void symbol(int context, int s);
  // Records residual r (|r| < 2^62) in the length alphabet (kRansLengthAlphabet).
  void length_residual(int context, std::int64_t r);
  // Appends `count` (0..64) bits of `value` to the raw-bit section, least significant first.
  void raw(std::uint64_t value, int count);
  // The coded bytes; the encoder is then spent.
  std::vector<std::uint8_t> finish();

 private:
  std::vector<std::vector<std::uint64_t>> counts_;  // [context][symbol]
  std::vector<std::uint16_t> coded_;                // context << 6 | symbol, in order
  std::vector<std::uint8_t> raw_;
  int raw_bits_ = 0;  // bits used in raw_.back()
};

}  // namespace motion::entropy
