// Internal: IBKF, the paper's key-frame baseline (docs/method.md#baselines; docs/codecs.md
// "IBKF"). Per segment, key frames shared by every channel are chosen by
// curve simplification; the decoder rebuilds the other frames by PCHIP
// (codecs/pchip.h) through the decoded key values.
//
// One chunk per segment: the u32 checksum of the segment's decoded values
// (with_checksum), then one range-coder stream: the key-frame gaps, then the
// key values, key by key, as last-key DPCM of Q = round(v / step_c). Zero
// bytes may follow (padding, docs/format.md). Parameter block: SPBLF's
// (channel_params). Lossless IBKF streams are SPBLF lossless under the IBKF id.
#pragma once

#include <cstdint>
#include <vector>

#include "channels/channel_model.h"
#include "entropy/residual_model.h"
#include "interpolate/pchip.h"

namespace motion::codecs {

// The encoder adds key frames until every frame of every channel c is within
// kIbkfTolerance x step_c of the input (rotation channels after unwrapping
// over the segment, so up to a multiple of 360 degrees). Key frames
// themselves are within step_c / 2. 2 by measurement (docs/codecs.md "IBKF").
inline constexpr double kIbkfTolerance = 2.0;

struct KeyModels {
  entropy::ResidualModel gap[entropy::kResidualBuckets];
  entropy::ResidualModel value[kTrackClasses][entropy::kResidualBuckets][entropy::kResidualBuckets];
};

// The SymbolLog stream of the key-frame gaps (the values use their class).
inline constexpr int kGapStream = kTrackClasses;
// |Q| and |Q - Q_prev| stay below this (the encoder keeps |Q| < 2^51).
inline constexpr std::int64_t kIbkfLimit = std::int64_t{1} << 52;

// The PCHIP slopes at key i of every channel. `y` and `slopes` are frame-major
// rows of `channels` values; only the key frames' rows are read and written.
void key_slopes(const std::vector<int>& keys, int i, const double* y, int channels, double* slopes);

// The curve of every channel at the frames strictly inside key interval i
// (keys i and i + 1), passed to emit(frame, channel, value).
template <typename Emit>
void interval_values(const std::vector<int>& keys, int i, const double* y, const double* slopes, int channels,
                     Emit emit) {
  const auto at = [](int k) { return static_cast<std::size_t>(k); };
  const int a = keys[at(i)];
  const int b = keys[at(i) + 1];
  const double* ya = y + at(a) * at(channels);
  const double* yb = y + at(b) * at(channels);
  const double* da = slopes + at(a) * at(channels);
  const double* db = slopes + at(b) * at(channels);
  for (int f = a + 1; f < b; ++f) {
    for (int c = 0; c < channels; ++c) {
      emit(f, c,
           hermite(static_cast<double>(a), static_cast<double>(b), ya[c], yb[c], da[c], db[c], static_cast<double>(f)));
    }
  }
}

// Fills the frames between the keys of `rows` (frame-major, the key frames' rows set).
void interpolate(const std::vector<int>& keys, int frames, int channels, double* rows);

}  // namespace motion::codecs
