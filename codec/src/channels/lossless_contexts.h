// Internal: the decisions of a lossless channel chunk (docs/format.md 7.2) and
// the coder-1 contexts they go to (15.4), shared by the encoder and decoder.
//
// A lossless chunk is a sequence of decisions: binary ones (plan mode, plan
// order, negative zero), residuals (plan scale step, exception count and
// gaps, decimal scale steps, values) and raw 32-bit words (exception values).
// Coder 0 gives each its adaptive model (ChannelModels); coder 1 a context
// of static-table rANS (entropy/rans_*.h, the length alphabet).
#pragma once

#include <array>
#include <cstdint>

#include "channels/channel_model.h"
#include "entropy/rans_shared.h"

namespace motion::codecs {

inline constexpr int kLosslessPlanMode = 0;
inline constexpr int kLosslessPlanScale = 1;
inline constexpr int kLosslessPlanOrder = 2;  // + 0..2
inline constexpr int kLosslessExceptions = 5;
inline constexpr int kLosslessNegativeZero = 6;                                   // + class
inline constexpr int kLosslessScale = 9;                                          // + class
inline constexpr int kLosslessValue = 12;                                         // + 3 x class + group of b_prev
inline constexpr int kLosslessRansContexts = kLosslessValue + 3 * kTrackClasses;  // 21

// The coder-1 context of a value residual: its class and the group of the
// bucket of the channel's previous residual (0; 1..3; 4..5).
inline int lossless_value_context(int cls, int b_prev) {
  return kLosslessValue + 3 * cls + (b_prev == 0 ? 0 : (b_prev <= 3 ? 1 : 2));
}

// The most symbols of each context's table: 2 for binary decisions, the
// length alphabet for residuals.
inline const std::uint8_t* lossless_symbol_limits() {
  static const auto limits = [] {
    std::array<std::uint8_t, kLosslessRansContexts> l{};
    l.fill(static_cast<std::uint8_t>(entropy::kRansLengthAlphabet));
    for (int c : {kLosslessPlanMode, kLosslessPlanOrder, kLosslessPlanOrder + 1, kLosslessPlanOrder + 2}) {
      l[static_cast<std::size_t>(c)] = 2;
    }
    for (int cls = 0; cls < kTrackClasses; ++cls) l[static_cast<std::size_t>(kLosslessNegativeZero + cls)] = 2;
    return l;
  }();
  return limits.data();
}

}  // namespace motion::codecs
