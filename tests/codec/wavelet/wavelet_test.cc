// The CDF 9/7 lifting transform: perfect reconstruction for every length and
// level count, vanishing moments, band layout.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wavelet/band_decoder.h"
#include "wavelet/band_encoder.h"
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
      for (int i = 0; i < n; ++i)
        worst = std::max(worst, std::fabs(y[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(i)]));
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

namespace motion::codecs {
namespace {

// The synthesis of each coefficient reaches no frame outside the support
// wavelet_segment gives it (ROI coding relies on it); mid-band, the support is
// the formula's.
TEST(WaveletSegment, SupportsBoundEverySynthesisBasis) {
  for (int n : {1, 2, 7, 64, 100, 256}) {
    for (int levels : {1, 3, 4, 8}) {
      const WaveletSegment ws = wavelet_segment(n, levels);
      for (int i = 0; i < n; ++i) {
        std::vector<double> x(static_cast<std::size_t>(n), 0.0);
        x[static_cast<std::size_t>(i)] = 1.0;
        wavelet::cdf97_inverse(x, ws.levels);
        int lo = n;
        int hi = -1;
        for (int f = 0; f < n; ++f) {
          if (std::fabs(x[static_cast<std::size_t>(f)]) > 1e-15) {
            lo = std::min(lo, f);
            hi = std::max(hi, f);
          }
        }
        ASSERT_GE(lo, ws.support_lo[static_cast<std::size_t>(i)])
            << "n " << n << " levels " << levels << " coefficient " << i;
        ASSERT_LE(hi, ws.support_hi[static_cast<std::size_t>(i)])
            << "n " << n << " levels " << levels << " coefficient " << i;
      }
    }
  }
  const WaveletSegment ws = wavelet_segment(256, 4);
  const int mid = ws.band_start[0] + ws.band_size[0] / 2;  // approx(4) coefficient 8: frame 128, reach 45
  EXPECT_EQ(ws.support_lo[static_cast<std::size_t>(mid)], 128 - 45);
  EXPECT_EQ(ws.support_hi[static_cast<std::size_t>(mid)], 128 + 45);
}

// Band gains make every band's quantisation add what a sample-domain step
// would: a unit step in each band gives unit energy.
TEST(WaveletSegment, GainsAreSynthesisNorms) {
  const WaveletSegment ws = wavelet_segment(256, 4);
  ASSERT_EQ(ws.gain.size(), 5u);
  for (std::size_t b = 0; b < ws.gain.size(); ++b) {
    std::vector<double> x(256, 0.0);
    x[static_cast<std::size_t>(ws.band_start[b] + ws.band_size[b] / 2)] = 1.0 / ws.gain[b];
    wavelet::cdf97_inverse(x, 4);
    double e = 0;
    for (double v : x) e += v * v;
    EXPECT_NEAR(e, 1.0, 1e-12);
  }
  EXPECT_GT(ws.gain[0], ws.gain[4]);  // the approximation's basis is the widest
}

}  // namespace
}  // namespace motion::codecs
