// Internal: what the static-table rANS encoder and decoder share (coder 1 of
// format version 2, docs/format.md 15.2).
//
// One symbol per residual, from an alphabet of kRansAlphabet symbols: 0 codes
// 0; 2k - 1 codes +k and 2k codes -k for k = 1..kRansDirect; kRansEscape codes
// a larger magnitude, whose bits follow in the chunk's raw-bit section. Every
// context has a table of 12-bit frequencies summing to exactly kRansTotal.
// kRansStates interleaved states of 32 bits, renormalised 16 bits at a time,
// symbol i on state i mod kRansStates.
#pragma once

#include <cstdint>

namespace motion::entropy {

inline constexpr int kRansBits = 12;
inline constexpr std::uint32_t kRansTotal = 1u << kRansBits;  // 4096
inline constexpr std::uint32_t kRansLower = 1u << 16;         // states live in [2^16, 2^32)
inline constexpr int kRansStates = 4;
inline constexpr int kRansDirect = 14;
inline constexpr int kRansEscape = 2 * kRansDirect + 1;  // 29
inline constexpr int kRansAlphabet = kRansEscape + 1;    // 30
// Escaped magnitudes: m = |r| - kRansDirect - 1 >= 0; the raw bits are the
// bit length n of m + 1 (kRansLengthBits bits), the n - 1 bits of m + 1 below
// its leading one, then the sign.
inline constexpr int kRansLengthBits = 6;
inline constexpr int kRansMaxLength = 62;  // so |r| < 2^62 + 15
// The most contexts a codec gives coder 1.
inline constexpr int kRansMaxContexts = 32;

// The second alphabet, of lossless channel chunks (docs/format.md 15.4): the
// symbol of a residual is the bit length n of its magnitude (0..62); the n - 1
// bits below the leading one and a sign bit follow in the raw-bit section.
// Binary decisions are symbols 0 and 1 of a table of their own.
inline constexpr int kRansLengthAlphabet = 63;
// The widest alphabet (symbols are 6 bits wide in the encoder's record).
inline constexpr int kRansMaxSymbols = 64;

// The symbol of a residual with |r| <= kRansDirect.
inline int rans_direct_symbol(std::int64_t r) {
  return r == 0 ? 0 : (r > 0 ? static_cast<int>(2 * r - 1) : static_cast<int>(-2 * r));
}

}  // namespace motion::entropy
