// IBKF encoding: key frames by curve simplification (ibkf_model.h).
#include "codecs/ibkf/ibkf_encoder.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "codecs/ibkf/ibkf_model.h"
#include "codecs/spblf/spblf_encoder.h"
#include "entropy/range_encoder.h"
#include "entropy/residual_encoder.h"
#include "quant/step_too_fine.h"

namespace motion::codecs {
namespace {

using entropy::residual_bucket;

std::size_t at(int i) { return static_cast<std::size_t>(i); }

// Curve simplification: starting from the segment's first and last frames,
// adds the frame whose worst channel error (in steps, against the PCHIP of
// the quantised keys `y`) is largest until every frame is within the
// tolerance. A new key j changes the slopes of keys j - 1 .. j + 1, and of
// an end key when it lies within two keys of it (end slopes read three
// keys): keys j - 2 .. j + 2 get new slopes, and only the intervals touching
// them are measured again.
std::vector<int> select_keys(const ChannelSetup& setup, const std::vector<double>& target, const std::vector<double>& y,
                             int frames) {
  std::vector<int> keys{0};
  if (frames > 1) keys.push_back(frames - 1);
  if (frames <= 2) return keys;
  const int channels = setup.channels();
  std::vector<double> inv(at(channels));
  for (int c = 0; c < channels; ++c) inv[at(c)] = 1.0 / setup.steps[at(c)];
  std::vector<double> slopes(at(frames) * at(channels), 0.0);
  std::vector<double> err(at(frames), 0.0);
  const auto refresh = [&](int lo, int hi) {  // the keys lo..hi have new neighbours
    for (int i = lo; i <= hi; ++i) key_slopes(keys, i, y.data(), channels, slopes.data());
    const int last = std::min(hi, static_cast<int>(keys.size()) - 2);
    for (int i = std::max(lo - 1, 0); i <= last; ++i) {
      std::fill(err.begin() + keys[at(i)] + 1, err.begin() + keys[at(i) + 1], 0.0);
      interval_values(keys, i, y.data(), slopes.data(), channels, [&](int f, int c, double v) {
        const double e = std::fabs(target[at(f) * at(channels) + at(c)] - v) * inv[at(c)];
        double& worst = err[at(f)];
        if (!(e <= worst)) worst = std::isnan(e) ? HUGE_VAL : e;  // NaN counts as the worst
      });
    }
  };
  refresh(0, 1);
  for (;;) {
    const int best = static_cast<int>(std::max_element(err.begin(), err.end()) - err.begin());
    if (err[at(best)] <= kIbkfTolerance) break;
    const int j = static_cast<int>(std::upper_bound(keys.begin(), keys.end(), best) - keys.begin());
    keys.insert(keys.begin() + j, best);
    err[at(best)] = 0.0;
    refresh(std::max(j - 2, 0), std::min(j + 2, static_cast<int>(keys.size()) - 1));
  }
  return keys;
}

StatusOr<CodedChunk> encode_segment(const ChannelSetup& setup, const double* rows, int frames, int stride,
                                    SymbolLog* log) {
  const int channels = setup.channels();
  const std::size_t n = at(frames) * at(channels);
  std::vector<double> target(n);  // rotations unwrapped over the segment
  std::vector<std::int64_t> q(n);
  std::vector<double> y(n);  // Q x step: what a key frame decodes to
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < channels; ++c) {
      const std::size_t k = at(f) * at(channels) + at(c);
      double v = rows[at(f) * at(stride) + at(c)];
      if (f > 0 && setup.classes[at(c)] == kRotation) v += 360.0 * std::round((target[k - at(channels)] - v) / 360.0);
      target[k] = v;
      const double x = v / setup.steps[at(c)];
      if (!(std::fabs(x) < 2.0e15)) {  // |Q| < 2^51, as SPBLF
        return step_too_fine("channel " + std::to_string(c) + " frame " + std::to_string(f) + ": the value", "2e15",
                             setup.steps[at(c)]);
      }
      q[k] = std::llround(x);
      y[k] = static_cast<double>(q[k]) * setup.steps[at(c)];
    }
  }
  const std::vector<int> keys = select_keys(setup, target, y, frames);
  auto models = std::make_unique<KeyModels>();
  entropy::RangeEncoder rc;
  int gap_bucket = 0;
  for (std::size_t i = 1; i < keys.size(); ++i) {
    const std::int64_t gap = keys[i] - keys[i - 1] - 1;
    entropy::encode_residual(rc, models->gap[gap_bucket], gap);
    if (log) log->by_class[kGapStream].push_back(gap);
    gap_bucket = residual_bucket(gap);
  }
  std::vector<std::int64_t> prev(at(channels), 0);
  std::vector<int> prev_bucket(at(channels), 0);
  std::vector<double> decoded(n, 0.0);
  for (int key : keys) {
    int frame_bucket = 0;
    for (int c = 0; c < channels; ++c) {
      const std::size_t k = at(key) * at(channels) + at(c);
      const std::int64_t r = q[k] - prev[at(c)];
      const int cls = setup.classes[at(c)];
      entropy::encode_residual(rc, models->value[cls][prev_bucket[at(c)]][frame_bucket], r);
      if (log) log->by_class[cls].push_back(r);
      prev[at(c)] = q[k];
      prev_bucket[at(c)] = residual_bucket(r);
      frame_bucket = prev_bucket[at(c)];
      decoded[k] = y[k];
    }
  }
  interpolate(keys, frames, channels, decoded.data());
  std::vector<std::uint8_t> chunk =
      with_checksum(values_checksum(decoded.data(), frames, channels, channels), rc.finish());
  pad_for_reader(&chunk, frames, channels);
  return CodedChunk{std::move(chunk), stream::kCoderRange};
}

}  // namespace

StatusOr<EncodedStream> encode_ibkf(const Clip& clip, stream::StreamHeader header, const std::vector<int>* given) {
  return encode_channel_codec(clip, std::move(header), given, "IBKF", encode_segment);
}

}  // namespace motion::codecs
