// Internal: the zeroth-order entropy of a symbol sequence (the paper's rate measure).
#pragma once

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace motion::entropy {

// Sum over symbols of -log2(frequency): the bits an ideal static coder of the
// sequence's own histogram would need.
inline double zeroth_order_entropy_bits(const std::vector<std::int64_t>& symbols) {
  std::unordered_map<std::int64_t, std::uint64_t> counts;
  for (std::int64_t s : symbols) ++counts[s];
  const double n = static_cast<double>(symbols.size());
  double bits = 0.0;
  for (const auto& [symbol, c] : counts) {
    const double cd = static_cast<double>(c);
    bits -= cd * std::log2(cd / n);
  }
  return bits;
}

}  // namespace motion::entropy
