#include "quant/decimal.h"

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace motion::quant {
namespace {

constexpr double kPow10[kMaxScale + 1] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                          1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
constexpr std::int64_t kSaturate = std::int64_t{1} << 58;  // keeps 3x of it in range for the predictors

}  // namespace

double pow10_exact(int k) { return kPow10[k]; }

bool shortest_decimal(double v, std::int64_t* digits, int* exponent) {
  if (!std::isfinite(v) || (v == 0.0 && std::signbit(v))) return false;
  if (v == 0.0) {
    *digits = 0;
    *exponent = 0;
    return true;
  }
  char buf[40];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  // "-d.ddddde-XX"
  const char* p = buf;
  bool negative = *p == '-';
  if (negative) ++p;
  std::int64_t d = 0;
  int fraction = 0;
  bool in_fraction = false;
  for (; p < r.ptr && *p != 'e'; ++p) {
    if (*p == '.') {
      in_fraction = true;
      continue;
    }
    d = d * 10 + (*p - '0');
    fraction += in_fraction ? 1 : 0;
  }
  int e = 0;
  if (p < r.ptr) std::from_chars(p + 1 + (p[1] == '+' ? 1 : 0), r.ptr, e);
  e -= fraction;
  while (d != 0 && d % 10 == 0) {
    d /= 10;
    ++e;
  }
  *digits = negative ? -d : d;
  *exponent = e;
  return true;
}

int digit_count(std::int64_t digits) {
  std::uint64_t m = digits < 0 ? 0 - static_cast<std::uint64_t>(digits) : static_cast<std::uint64_t>(digits);
  int n = 1;
  while (m >= 10) {
    m /= 10;
    ++n;
  }
  return n;
}

bool to_scaled(double v, int k, std::int64_t* n) {
  std::int64_t digits = 0;
  int exponent = 0;
  if (!shortest_decimal(v, &digits, &exponent)) return false;
  return to_scaled(v, digits, exponent, k, n);
}

bool to_scaled(double v, std::int64_t digits, int exponent, int k, std::int64_t* n) {
  if (k < 0 || k > kMaxScale) return false;
  int shift = exponent + k;
  if (shift < 0) return false;
  std::int64_t x = digits;
  for (; shift > 0; --shift) {
    if (x > kMaxExact / 10 || x < -kMaxExact / 10) return false;
    x *= 10;
  }
  if (x >= kMaxExact || x <= -kMaxExact) return false;
  if (from_scaled(x, k) != v) return false;
  *n = x;
  return true;
}

std::int64_t rescale(std::int64_t n, int from, int to) {
  if (to >= from) {
    for (int i = from; i < to; ++i) {
      if (n > kSaturate / 10) return kSaturate;
      if (n < -kSaturate / 10) return -kSaturate;
      n *= 10;
    }
    return n;
  }
  std::int64_t div = 1;
  for (int i = to; i < from && div <= kSaturate / 10; ++i) div *= 10;
  const std::int64_t q = n / div;
  const std::int64_t rem = n % div;
  if (2 * std::llabs(rem) >= div) return q + (n < 0 ? -1 : 1);
  return q;
}

}  // namespace motion::quant
