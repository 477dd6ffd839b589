#include "wavelet/cdf97.h"

namespace motion::wavelet {
namespace {

// Lifting coefficients of the CDF 9/7 filter pair (JPEG 2000 Part 1, irreversible).
constexpr double kAlpha = -1.586134342059924;
constexpr double kBeta = -0.052980118572961;
constexpr double kGamma = 0.882911075530934;
constexpr double kDelta = 0.443506852043971;
constexpr double kK = 1.230174104914001;

// Whole-sample symmetric extension: x[-j] = x[j], x[n-1+j] = x[n-1-j].
int mirror(int j, int n) {
  if (j < 0) return -j;
  if (j >= n) return 2 * (n - 1) - j;
  return j;
}

// x[i] += c * (x[i-1] + x[i+1]) for i = first, first+2, ... (interleaved signal).
void lift(double* x, int n, int first, double c) {
  for (int i = first; i < n; i += 2) x[i] += c * (x[mirror(i - 1, n)] + x[mirror(i + 1, n)]);
}

void forward_level(double* x, int n, std::vector<double>& tmp) {
  if (n < 2) return;
  lift(x, n, 1, kAlpha);
  lift(x, n, 0, kBeta);
  lift(x, n, 1, kGamma);
  lift(x, n, 0, kDelta);
  const int lows = (n + 1) / 2;
  tmp.assign(x, x + n);
  for (int i = 0; i < lows; ++i) x[i] = tmp[static_cast<std::size_t>(2 * i)] / kK;
  for (int i = 0; i < n / 2; ++i) x[lows + i] = tmp[static_cast<std::size_t>(2 * i + 1)] * kK;
}

}  // namespace

void cdf97_inverse_level(double* x, int n, std::vector<double>& tmp) {
  if (n < 2) return;
  const int lows = (n + 1) / 2;
  tmp.assign(x, x + n);
  for (int i = 0; i < lows; ++i) x[2 * i] = tmp[static_cast<std::size_t>(i)] * kK;
  for (int i = 0; i < n / 2; ++i) x[2 * i + 1] = tmp[static_cast<std::size_t>(lows + i)] / kK;
  lift(x, n, 0, -kDelta);
  lift(x, n, 1, -kGamma);
  lift(x, n, 0, -kBeta);
  lift(x, n, 1, -kAlpha);
}

int max_levels(int n) {
  int levels = 0;
  while ((2 << levels) <= n) ++levels;
  return levels;
}

std::vector<int> band_sizes(int n, int levels) {
  std::vector<int> details;
  int len = n;
  for (int l = 0; l < levels; ++l) {
    details.push_back(len / 2);
    len = (len + 1) / 2;
  }
  std::vector<int> sizes{len};
  for (auto it = details.rbegin(); it != details.rend(); ++it) sizes.push_back(*it);
  return sizes;
}

void cdf97_forward(std::vector<double>& x, int levels) {
  std::vector<double> tmp;
  int len = static_cast<int>(x.size());
  for (int l = 0; l < levels && len >= 2; ++l) {
    forward_level(x.data(), len, tmp);
    len = (len + 1) / 2;
  }
}

void cdf97_inverse(std::vector<double>& x, int levels) {
  std::vector<int> lens;
  int len = static_cast<int>(x.size());
  for (int l = 0; l < levels && len >= 2; ++l) {
    lens.push_back(len);
    len = (len + 1) / 2;
  }
  std::vector<double> tmp;
  for (auto it = lens.rbegin(); it != lens.rend(); ++it) cdf97_inverse_level(x.data(), *it, tmp);
}

}  // namespace motion::wavelet
