// Internal: what the channel encoder and decoder share (SPBLF, and the channel
// tracks other codecs code the same way).
//
// A segment of C channels x F frames is coded frame-major (frame 0's channels,
// then frame 1's, ...) through one range coder. Lossless: each channel's values
// are integers on a decimal scale (quant/decimal.h) predicted by a polynomial
// of order 0..2 over the previous values; values with no exact integer form
// (-0, or beyond the scale) are exceptions carried raw. Step modes: each value
// is quantised to Q = round(v / step_c) and Q - Q_prev is coded (last-frame
// DPCM). Residuals are coded with models chosen by the channel's class and the
// size of the previous residual of the same channel and of the previous
// channel in the same frame.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "entropy/residual_model.h"
#include "motion/skeleton.h"
#include "motion/wire_ids.h"
#include "predict/rotation_predictor.h"
#include "stream/chunk_framing.h"

namespace motion::codecs {

enum TrackClass : int { kRootPosition = 0, kPosition = 1, kRotation = 2, kTrackClasses = 3 };

// Per-channel class from the skeleton.
std::vector<int> channel_classes(const Skeleton& sk);

// Which coder an encoder gives a lossless chunk (docs/format.md 15.4).
enum class LosslessCoder : int {
  kRange,    // coder 0 only (format version 1)
  kSmaller,  // the smaller of coder 0 and coder 1 (coder 0 on a tie)
  kRans,     // coder 1, which decodes faster (--favour-speed)
};

// What a lossless encode uses unless it favours decoding speed.
inline constexpr LosslessCoder kDefaultLosslessCoder = LosslessCoder::kSmaller;

struct ChannelSetup {
  CodingMode mode = CodingMode::kLossless;
  LosslessCoder lossless_coder = LosslessCoder::kRange;  // encoder only
  std::vector<int> classes;                              // per channel
  std::vector<double> steps;                             // per channel, step modes only
  std::vector<RotationTriple> triples;
  std::vector<int> triple_of;  // per channel: index into triples, or -1
  int channels() const { return static_cast<int>(classes.size()); }
};

// Classes, triples and triple_of from the skeleton.
void describe_channels(const Skeleton& sk, ChannelSetup* setup);

// Predictor orders: 0..2 polynomial, kRotationOrder rotation-space (triples only).
inline constexpr int kRotationOrder = 3;

// Per channel, per segment, lossless only.
struct LosslessPlan {
  DecimalMode mode = DecimalMode::kFixed;
  int scale = 0;  // kFixed: k; kRelative: P significant digits
  int order = 1;  // predictor order 0..2, or kRotationOrder
};

struct ChannelModels {
  entropy::ResidualModel value[kTrackClasses][entropy::kResidualBuckets][entropy::kResidualBuckets];
  entropy::ResidualModel scale[kTrackClasses];
  entropy::ResidualModel plan_scale;
  entropy::ResidualModel exceptions;
  entropy::BitModel plan_mode;
  entropy::BitModel plan_order[3];
  entropy::BitModel negative_zero[kTrackClasses];
};

// Scale k of value n-digits in kRelative mode: P - 1 - floor(log10 |v|).
inline int relative_scale(int p, std::int64_t digits, int exponent) {
  int count = 1;
  std::uint64_t m = digits < 0 ? 0 - static_cast<std::uint64_t>(digits) : static_cast<std::uint64_t>(digits);
  while (m >= 10) {
    m /= 10;
    ++count;
  }
  return p - 1 - (count - 1 + exponent);
}

// Polynomial prediction from the last `have` values (h[0] newest), all at one scale.
inline std::int64_t predict_polynomial(const std::int64_t* h, int have, int order) {
  const int o = order < have - 1 ? order : have - 1;
  std::int64_t p = 0;
  if (o < 0) {
    p = 0;
  } else if (o == 0) {
    p = h[0];
  } else if (o == 1) {
    p = 2 * h[0] - h[1];
  } else {
    p = 3 * h[0] - 3 * h[1] + h[2];
  }
  constexpr std::int64_t kLimit = std::int64_t{1} << 60;
  return p > kLimit ? kLimit : (p < -kLimit ? -kLimit : p);
}

// A channel's prediction history for lossless coding.
struct History {
  std::int64_t n[3] = {0, 0, 0};  // newest first, each at its own scale k[i]
  int k[3] = {0, 0, 0};
  int have = 0;
  int last_scale = 0;
  void push(std::int64_t value, int scale) {
    n[2] = n[1];
    k[2] = k[1];
    n[1] = n[0];
    k[1] = k[0];
    n[0] = value;
    k[0] = scale;
    have = have < 3 ? have + 1 : 3;
    last_scale = scale;
  }
};

// The history entry for an exception value: its nearest integer at `scale`
// (0 when out of range), so prediction goes on identically on both sides.
std::int64_t exception_history_value(double v, int scale);

// Prediction at scale k from the history.
std::int64_t predict_at(const History& h, int k, int order);

// A double prediction on decimal scale k (0 when out of range).
std::int64_t scaled_prediction(double v, int k);

// The lossless prediction of a value at scale k: polynomial orders from the
// history; kRotationOrder from `rotation` (the joint's rotation-space
// prediction, valid from the segment's third frame; before it, order 1).
inline std::int64_t predict_value(const History& h, int k, int order, const double* rotation) {
  if (order == kRotationOrder) return rotation ? scaled_prediction(*rotation, k) : predict_at(h, k, 1);
  return predict_at(h, k, order);
}

// The rotation-space predictors of a segment's triples, frame by frame.
class TriplePredictors {
 public:
  // For each wanted triple, the RotationPredictor of segment frame f >= 2
  // (`rows` points at the segment's frame 0); others none. Reuses the matrix
  // of row f - 2 computed by begin(f - 1), if it was called.
  void begin(const ChannelSetup& setup, const double* rows, int f, int stride, const std::vector<bool>& wanted);
  // The prediction of channel c (a triple channel with a predictor) given the
  // current row's already-decoded values.
  double prediction(const ChannelSetup& setup, int c, const double* row) const;

 private:
  std::vector<std::optional<RotationPredictor>> predictors_;
  std::vector<Eigen::Matrix3d> last_;  // per triple: the matrix of row last_row_[i]
  std::vector<int> last_row_;          // -1: none
};

}  // namespace motion::codecs
