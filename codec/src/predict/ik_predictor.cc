#include "predict/ik_predictor.h"

#include <cmath>

namespace motion::predict {

std::vector<double> damped_least_squares_step(const std::vector<double>& jacobian, int m, int n,
                                              const std::vector<double>& dx, const std::vector<double>& v,
                                              double lambda) {
  std::vector<double> da(v);
  if (m == 0 || n == 0) return da;
  const auto J = [&](int i, int j) { return jacobian[static_cast<std::size_t>(i) * n + j]; };
  // e = dx - J v
  std::vector<double> e(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) {
    double s = dx[static_cast<std::size_t>(i)];
    for (int j = 0; j < n; ++j) s -= J(i, j) * v[static_cast<std::size_t>(j)];
    e[static_cast<std::size_t>(i)] = s;
  }
  // A = J J^T + lambda^2 I (symmetric positive definite), lower triangle.
  std::vector<double> a(static_cast<std::size_t>(m) * m, 0.0);
  const auto A = [&](int i, int j) -> double& { return a[static_cast<std::size_t>(i) * m + j]; };
  for (int i = 0; i < m; ++i) {
    for (int k = 0; k <= i; ++k) {
      double s = 0.0;
      for (int j = 0; j < n; ++j) s += J(i, j) * J(k, j);
      A(i, k) = s;
    }
    A(i, i) += lambda * lambda;
  }
  // Cholesky A = L L^T in place (lower).
  for (int j = 0; j < m; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= A(j, k) * A(j, k);
    if (!(d > 0.0)) return da;  // degenerate: fall back to constant velocity
    const double l = std::sqrt(d);
    A(j, j) = l;
    for (int i = j + 1; i < m; ++i) {
      double s = A(i, j);
      for (int k = 0; k < j; ++k) s -= A(i, k) * A(j, k);
      A(i, j) = s / l;
    }
  }
  // Solve L y = e, L^T z = y.
  std::vector<double> z(e);
  for (int i = 0; i < m; ++i) {
    double s = z[static_cast<std::size_t>(i)];
    for (int k = 0; k < i; ++k) s -= A(i, k) * z[static_cast<std::size_t>(k)];
    z[static_cast<std::size_t>(i)] = s / A(i, i);
  }
  for (int i = m - 1; i >= 0; --i) {
    double s = z[static_cast<std::size_t>(i)];
    for (int k = i + 1; k < m; ++k) s -= A(k, i) * z[static_cast<std::size_t>(k)];
    z[static_cast<std::size_t>(i)] = s / A(i, i);
  }
  // da = v + J^T z
  for (int j = 0; j < n; ++j) {
    double s = 0.0;
    for (int i = 0; i < m; ++i) s += J(i, j) * z[static_cast<std::size_t>(i)];
    da[static_cast<std::size_t>(j)] += s;
  }
  return da;
}

}  // namespace motion::predict
