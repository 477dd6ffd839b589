// The CDF 9/7 lifting transform: perfect reconstruction for every length and
// level count, vanishing moments, band layout.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wavelet/cdf97.h"

namespace motion::wavelet {
namespace {

TEST(Cdf97, PerfectReconstructionForEveryLengthAndLevel) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 50.0);
  for (int n = 1; n <= 130; ++n) {
    std::vector<double> x(static_cast<std::size_t>(n));
    for (double& v : x) v = g(rng);
    for (int levels = 0; levels <= max_levels(n); ++levels) {
      std::vector<double> y = x;
      cdf97_forward(y, levels);
      if (levels > 0 && n > 1) {
        EXPECT_NE(y, x) << "n=" << n << " levels=" << levels << ": the transform did nothing";
      }
      cdf97_inverse(y, levels);
      double worst = 0;
      for (int i = 0; i < n; ++i) worst = std::max(worst, std::fabs(y[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(i)]));
      ASSERT_LE(worst, 1e-12) << "n=" << n << " levels=" << levels;
    }
  }
}

TEST(Cdf97, CubicSignalsHaveNoDetailAwayFromTheEnds) {
  // Four vanishing moments: a cubic leaves interior detail coefficients ~0.
  const int n = 64;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = 0.001 * i * i * i - 0.2 * i * i + 3 * i + 7;
  std::vector<double> y = x;
  cdf97_forward(y, 1);
  for (int i = 32 + 3; i < 64 - 3; ++i) EXPECT_NEAR(y[static_cast<std::size_t>(i)], 0.0, 1e-9) << i;
  // The approximation of a constant stays constant (DC passes), away from nothing.
  std::vector<double> c(n, 5.0);
  cdf97_forward(c, 1);
  for (int i = 0; i < 32; ++i) EXPECT_NEAR(c[static_cast<std::size_t>(i)], c[0], 1e-12);
  for (int i = 32; i < 64; ++i) EXPECT_NEAR(c[static_cast<std::size_t>(i)], 0.0, 1e-12);
}

TEST(Cdf97, BandSizesAndLevels) {
  EXPECT_EQ(max_levels(1), 0);
  EXPECT_EQ(max_levels(2), 1);
  EXPECT_EQ(max_levels(7), 2);
  EXPECT_EQ(max_levels(8), 3);
  EXPECT_EQ(band_sizes(13, 3), (std::vector<int>{2, 2, 3, 6}));
  EXPECT_EQ(band_sizes(8, 0), (std::vector<int>{8}));
  int total = 0;
  for (int s : band_sizes(1000, max_levels(1000))) total += s;
  EXPECT_EQ(total, 1000);
}

}  // namespace
}  // namespace motion::wavelet
