#include "interpolate/pchip.h"

#include <algorithm>
#include <cmath>

namespace motion::codecs {
namespace {

int sign(double v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }

}  // namespace

double pchip_interior_slope(double h_before, double delta_before, double h_after, double delta_after) {
  const int s = sign(delta_before);
  if (s == 0 || s != sign(delta_after)) return 0.0;
  const double w1 = 2.0 * h_after + h_before;
  const double w2 = h_after + 2.0 * h_before;
  return (w1 + w2) / (w1 / delta_before + w2 / delta_after);
}

double pchip_end_slope(double h0, double delta0, double h1, double delta1) {
  const double d = ((2.0 * h0 + h1) * delta0 - h0 * delta1) / (h0 + h1);
  if (sign(d) != sign(delta0)) return 0.0;
  if (sign(delta0) != sign(delta1) && std::fabs(d) > std::fabs(3.0 * delta0)) return 3.0 * delta0;
  return d;
}

double hermite(double x0, double x1, double y0, double y1, double d0, double d1, double t) {
  const double h = x1 - x0;
  const double s = (t - x0) / h;
  const double u = 1.0 - s;
  const double h01 = s * s * (3.0 - 2.0 * s);
  const double h10 = s * u * u;
  const double h11 = -(s * s * u);
  return y0 + (y1 - y0) * h01 + h * (d0 * h10 + d1 * h11);
}

std::vector<double> pchip(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& t) {
  const int n = static_cast<int>(x.size());
  std::vector<double> out(t.size(), n == 1 ? y[0] : 0.0);
  if (n < 2) return out;
  std::vector<double> d(x.size());
  const auto xs = [&](int k) { return x[static_cast<std::size_t>(k)]; };
  const auto ys = [&](int k) { return y[static_cast<std::size_t>(k)]; };
  for (int i = 0; i < n; ++i) d[static_cast<std::size_t>(i)] = pchip_slope_at(n, i, xs, ys);
  for (std::size_t j = 0; j < t.size(); ++j) {
    const auto it = std::upper_bound(x.begin() + 1, x.end() - 1, t[j]);
    const std::size_t k = static_cast<std::size_t>(it - x.begin()) - 1;
    out[j] = hermite(x[k], x[k + 1], y[k], y[k + 1], d[k], d[k + 1], t[j]);
  }
  return out;
}

}  // namespace motion::codecs
