// Internal: exact decimal views of doubles, for lossless coding.
//
// A BVH value was printed as a decimal; its shortest round-trip form is an
// integer `digits` times 10^`exponent`. At a decimal scale k (0..22) the value
// is the integer n = v * 10^k when that product is an integer below 2^53, and
// then v == double(n) / 10^k exactly (one correctly rounded division of two
// exact doubles gives the nearest double to n / 10^k, which is v).
#pragma once

#include <cstdint>

namespace motion::quant {

inline constexpr int kMaxScale = 22;  // 10^22 is the largest exact power of ten
inline constexpr std::int64_t kMaxExact = std::int64_t{1} << 53;

// Shortest decimal of a finite v: v == digits * 10^exponent, digits without
// trailing zeros (0 for zero). Returns false for -0 and non-finite values.
bool shortest_decimal(double v, std::int64_t* digits, int* exponent);

// Number of significant digits of |digits| (1 for 0).
int digit_count(std::int64_t digits);

// 10^k as an exact double, k in 0..22.
double pow10_exact(int k);

// n at scale k for v, or false when v is not exactly n / 10^k with |n| < 2^53.
bool to_scaled(double v, int k, std::int64_t* n);
// The same from v's shortest decimal (digits, exponent), already computed.
bool to_scaled(double v, std::int64_t digits, int exponent, int k, std::int64_t* n);

// The value n / 10^k (k in 0..22).
inline double from_scaled(std::int64_t n, int k) { return static_cast<double>(n) / pow10_exact(k); }

// n * 10^(to - from) with rounding half away from zero when to < from, saturating at +-2^58.
std::int64_t rescale(std::int64_t n, int from, int to);

}  // namespace motion::quant
