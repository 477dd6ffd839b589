// Internal: piecewise cubic Hermite interpolation with Fritsch-Carlson
// monotone slopes (PCHIP), as IBKF's decoder rebuilds frames between key
// frames. Plain IEEE double arithmetic in a fixed order (the build disables
// contraction), so an encoder and a decoder compute the same bits.
//
// Knots x_0 < ... < x_{n-1} with values y_k; h_k = x_{k+1} - x_k and
// delta_k = (y_{k+1} - y_k) / h_k. Slopes d_k:
//   n = 1: 0; n = 2: delta_0 at both knots (a straight line);
//   interior: 0 where delta_{k-1} and delta_k differ in sign or either is 0,
//     else the weighted harmonic mean (w1 + w2) / (w1 / delta_{k-1} + w2 / delta_k),
//     w1 = 2 h_k + h_{k-1}, w2 = h_k + 2 h_{k-1};
//   ends: the three-point estimate ((2 h_0 + h_1) delta_0 - h_0 delta_1) / (h_0 + h_1),
//     0 when its sign differs from delta_0's, and 3 delta_0 when delta_0 and delta_1
//     differ in sign and it exceeds 3 |delta_0| (mirrored at the last knot).
// On each interval the curve is monotone wherever the data are, and it passes
// through every knot.
#pragma once

#include <vector>

namespace motion::codecs {

// Interior slope from the intervals on either side of a knot.
double pchip_interior_slope(double h_before, double delta_before, double h_after, double delta_after);
// End slope from the end interval (h0, delta0) and its neighbour (h1, delta1).
double pchip_end_slope(double h0, double delta0, double h1, double delta1);

// Slope at knot i of n, with x(k) and y(k) giving knot k. Reads knots i-1..i+1
// (interior) or the three end knots.
template <typename X, typename Y>
double pchip_slope_at(int n, int i, X x, Y y) {
  if (n < 2) return 0.0;
  const auto delta = [&](int k) { return (y(k + 1) - y(k)) / (x(k + 1) - x(k)); };
  if (n == 2) return delta(0);
  if (i == 0) return pchip_end_slope(x(1) - x(0), delta(0), x(2) - x(1), delta(1));
  if (i == n - 1) return pchip_end_slope(x(n - 1) - x(n - 2), delta(n - 2), x(n - 2) - x(n - 3), delta(n - 3));
  return pchip_interior_slope(x(i) - x(i - 1), delta(i - 1), x(i + 1) - x(i), delta(i));
}

// The cubic Hermite curve of [x0, x1] (values y0, y1, slopes d0, d1) at t:
// y0 + (y1 - y0) h01(s) + h (d0 h10(s) + d1 h11(s)), s = (t - x0) / h.
double hermite(double x0, double x1, double y0, double y1, double d0, double d1, double t);

// The PCHIP through (x, y) (n >= 1 knots, strictly increasing x) at each t;
// t outside [x_0, x_{n-1}] takes the end interval's cubic.
std::vector<double> pchip(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& t);

}  // namespace motion::codecs
