// Laplacian integer residuals (the shape the codecs' residuals have), for the entropy coder tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace motion::entropy {

// n residuals round(|e|) with random sign, e exponential with mean `scale`.
inline std::vector<std::int64_t> laplacian(std::size_t n, double scale, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::exponential_distribution<double> e(1.0 / scale);
  std::bernoulli_distribution s(0.5);
  std::vector<std::int64_t> v(n);
  for (auto& x : v) {
    const double m = std::floor(e(rng) + 0.5);
    x = static_cast<std::int64_t>(s(rng) ? -m : m);
  }
  return v;
}

}  // namespace motion::entropy
