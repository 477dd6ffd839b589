#include "codecs/ibkf/ibkf_model.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

}  // namespace

void key_slopes(const std::vector<int>& keys, int i, const double* y, int channels, double* slopes) {
  const int n = static_cast<int>(keys.size());
  const auto x = [&](int k) { return static_cast<double>(keys[at(k)]); };
  for (int c = 0; c < channels; ++c) {
    const auto yc = [&](int k) { return y[at(keys[at(k)]) * at(channels) + at(c)]; };
    slopes[at(keys[at(i)]) * at(channels) + at(c)] = pchip_slope_at(n, i, x, yc);
  }
}

void interpolate(const std::vector<int>& keys, int frames, int channels, double* rows) {
  std::vector<double> slopes(at(frames) * at(channels), 0.0);
  for (int i = 0; i < static_cast<int>(keys.size()); ++i) key_slopes(keys, i, rows, channels, slopes.data());
  for (int i = 0; i + 1 < static_cast<int>(keys.size()); ++i) {
    interval_values(keys, i, rows, slopes.data(), channels,
                    [&](int f, int c, double v) { rows[at(f) * at(channels) + at(c)] = v; });
  }
}

}  // namespace motion::codecs
