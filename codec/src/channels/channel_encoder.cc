#include "channels/channel_encoder.h"

#include <bit>
#include <cmath>
#include <memory>

#include "entropy/range_encoder.h"
#include "entropy/residual_encoder.h"
#include "quant/decimal.h"
#include "quant/step_too_fine.h"

namespace motion::codecs {
namespace {

using entropy::RangeEncoder;

struct Scaled {
  std::int64_t n = 0;
  int k = 0;
  bool exception = false;
  bool negative_zero = false;
};

// A value's shortest decimal, computed once.
struct Decimal {
  std::int64_t digits = 0;
  int exponent = 0;
  bool ok = false;  // false for -0 and non-finite values
};

// The channel's values under a lossless plan's mode and scale.
std::vector<Scaled> scale_values(const double* rows, const std::vector<Decimal>& dec, int frames, int stride, int c,
                                 DecimalMode mode, int scale) {
  std::vector<Scaled> out(static_cast<std::size_t>(frames));
  int prev_k = mode == DecimalMode::kFixed ? scale : scale - 1;
  for (int f = 0; f < frames; ++f) {
    const double v = rows[static_cast<std::size_t>(f) * stride + c];
    Scaled& s = out[static_cast<std::size_t>(f)];
    if (v == 0.0) {  // either sign: n = 0 at the previous scale, sign coded apart
      s.k = prev_k;
      s.negative_zero = std::signbit(v);
      continue;
    }
    const Decimal& d = dec[static_cast<std::size_t>(f)];
    if (!d.ok) {
      s.exception = true;
      s.k = prev_k;
      continue;
    }
    const int k = mode == DecimalMode::kRelative ? relative_scale(scale, d.digits, d.exponent) : scale;
    s.k = k;
    s.exception = !quant::to_scaled(v, d.digits, d.exponent, k, &s.n);
    if (s.exception) s.k = prev_k;
    prev_k = s.k;
  }
  return out;
}

int bits_of(std::int64_t r) {
  const std::uint64_t m = r < 0 ? 0 - static_cast<std::uint64_t>(r) : static_cast<std::uint64_t>(r);
  return m == 0 ? 1 : 2 * static_cast<int>(std::bit_width(m)) + 1;
}

// Approximate cost in bits of a scaled sequence with a predictor order.
double plan_cost(const std::vector<Scaled>& seq, const double* rows, int stride, int c, DecimalMode mode, int scale,
                 int order, const std::vector<double>& rotation) {
  History h;
  h.last_scale = mode == DecimalMode::kFixed ? scale : scale - 1;
  double bits = 0;
  for (std::size_t f = 0; f < seq.size(); ++f) {
    const Scaled& s = seq[f];
    if (s.exception) {
      bits += 80;
      h.push(exception_history_value(rows[f * static_cast<std::size_t>(stride) + static_cast<std::size_t>(c)],
                                     h.last_scale),
             h.last_scale);
      continue;
    }
    if (mode == DecimalMode::kRelative) bits += s.k == h.last_scale ? 0.2 : 4.0;
    const double* rot = f >= 2 && !rotation.empty() ? &rotation[f] : nullptr;
    bits += bits_of(s.n - predict_value(h, s.k, order, rot));
    h.push(s.n, s.k);
  }
  return bits;
}

struct ChannelPlanChoice {
  LosslessPlan plan;
  std::vector<Scaled> values;
};

// `rotation`: the channel's rotation-space predictions per frame (empty when not a triple channel).
ChannelPlanChoice choose_plan(const double* rows, int frames, int stride, int c, const std::vector<double>& rotation) {
  int fixed_k = 0;
  int digits_max = 1;
  std::vector<Decimal> dec(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    Decimal& d = dec[static_cast<std::size_t>(f)];
    d.ok = quant::shortest_decimal(rows[static_cast<std::size_t>(f) * stride + c], &d.digits, &d.exponent);
    if (!d.ok || d.digits == 0) continue;
    if (-d.exponent > fixed_k) fixed_k = -d.exponent;
    const int dc = quant::digit_count(d.digits);
    if (dc > digits_max) digits_max = dc;
  }
  if (fixed_k > quant::kMaxScale) fixed_k = quant::kMaxScale;
  ChannelPlanChoice best;
  double best_cost = 0;
  bool have = false;
  const int max_order = rotation.empty() ? 2 : kRotationOrder;
  for (DecimalMode mode : {DecimalMode::kFixed, DecimalMode::kRelative}) {
    const int scale = mode == DecimalMode::kFixed ? fixed_k : digits_max;
    std::vector<Scaled> seq = scale_values(rows, dec, frames, stride, c, mode, scale);
    for (int order = 0; order <= max_order; ++order) {
      const double cost = plan_cost(seq, rows, stride, c, mode, scale, order, rotation);
      if (!have || cost < best_cost) {
        have = true;
        best_cost = cost;
        best.plan = {mode, scale, order};
        best.values = seq;
      }
    }
  }
  return best;
}

// Context bucket of a residual.
int bucket(std::int64_t r) { return entropy::residual_bucket(r); }

StatusOr<std::vector<std::uint8_t>> encode_lossless(const ChannelSetup& setup, const double* rows, int frames,
                                                    int stride, SymbolLog* log) {
  const int channels = setup.channels();
  auto models = std::make_unique<ChannelModels>();
  RangeEncoder rc;
  // Rotation-space predictions of every triple channel, per frame.
  std::vector<std::vector<double>> rotation(static_cast<std::size_t>(channels));
  {
    const std::vector<bool> all(setup.triples.size(), true);
    std::vector<std::optional<RotationPredictor>> predictors;
    for (int c = 0; c < channels; ++c) {
      if (setup.triple_of[static_cast<std::size_t>(c)] >= 0)
        rotation[static_cast<std::size_t>(c)].assign(static_cast<std::size_t>(frames), 0.0);
    }
    for (int f = 2; f < frames; ++f) {
      begin_triples(setup, rows, f, stride, all, &predictors);
      const double* row = rows + static_cast<std::size_t>(f) * stride;
      for (int c = 0; c < channels; ++c) {
        std::vector<double>& r = rotation[static_cast<std::size_t>(c)];
        if (!r.empty()) r[static_cast<std::size_t>(f)] = triple_prediction(setup, predictors, c, row);
      }
    }
  }
  std::vector<ChannelPlanChoice> plans(static_cast<std::size_t>(channels));
  int prev_scale = 0;
  for (int c = 0; c < channels; ++c) {
    ChannelPlanChoice& p = plans[static_cast<std::size_t>(c)];
    p = choose_plan(rows, frames, stride, c, rotation[static_cast<std::size_t>(c)]);
    rc.encode_bit(models->plan_mode, p.plan.mode == DecimalMode::kRelative ? 1 : 0);
    entropy::encode_residual(rc, models->plan_scale, p.plan.scale - prev_scale);
    prev_scale = p.plan.scale;
    rc.encode_bit(models->plan_order[0], p.plan.order >= 1 ? 1 : 0);
    if (p.plan.order >= 1) rc.encode_bit(models->plan_order[1], p.plan.order >= 2 ? 1 : 0);
    if (p.plan.order >= 2 && setup.triple_of[static_cast<std::size_t>(c)] >= 0) {
      rc.encode_bit(models->plan_order[2], p.plan.order == kRotationOrder ? 1 : 0);
    }
  }
  // Exceptions, frame-major index order, raw 64-bit values.
  std::vector<std::int64_t> exception_index;
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < channels; ++c) {
      if (plans[static_cast<std::size_t>(c)].values[static_cast<std::size_t>(f)].exception) {
        exception_index.push_back(static_cast<std::int64_t>(f) * channels + c);
      }
    }
  }
  entropy::encode_residual(rc, models->exceptions, static_cast<std::int64_t>(exception_index.size()));
  std::int64_t last = -1;
  for (std::int64_t idx : exception_index) {
    entropy::encode_residual(rc, models->exceptions, idx - last - 1);
    last = idx;
    const double v = rows[static_cast<std::size_t>(idx / channels) * stride + static_cast<std::size_t>(idx % channels)];
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
    rc.encode_direct(static_cast<std::uint32_t>(bits >> 32), 32);
    rc.encode_direct(static_cast<std::uint32_t>(bits), 32);
  }
  std::vector<History> hist(static_cast<std::size_t>(channels));
  std::vector<int> prev_bucket(static_cast<std::size_t>(channels), 0);
  for (int c = 0; c < channels; ++c) {
    const LosslessPlan& pl = plans[static_cast<std::size_t>(c)].plan;
    hist[static_cast<std::size_t>(c)].last_scale = pl.mode == DecimalMode::kFixed ? pl.scale : pl.scale - 1;
  }
  for (int f = 0; f < frames; ++f) {
    int frame_bucket = 0;
    for (int c = 0; c < channels; ++c) {
      const std::size_t cu = static_cast<std::size_t>(c);
      const LosslessPlan& pl = plans[cu].plan;
      const Scaled& s = plans[cu].values[static_cast<std::size_t>(f)];
      History& h = hist[cu];
      const int cls = setup.classes[cu];
      if (s.exception) {
        h.push(exception_history_value(rows[static_cast<std::size_t>(f) * stride + cu], h.last_scale), h.last_scale);
        continue;
      }
      if (pl.mode == DecimalMode::kRelative) entropy::encode_residual(rc, models->scale[cls], s.k - h.last_scale);
      const double* rot = f >= 2 && !rotation[cu].empty() ? &rotation[cu][static_cast<std::size_t>(f)] : nullptr;
      const std::int64_t r = s.n - predict_value(h, s.k, pl.order, rot);
      entropy::encode_residual(rc, models->value[cls][prev_bucket[cu]][frame_bucket], r);
      if (s.n == 0) rc.encode_bit(models->negative_zero[cls], s.negative_zero ? 1 : 0);
      if (log) log->by_class[cls].push_back(r);
      prev_bucket[cu] = bucket(r);
      frame_bucket = prev_bucket[cu];
      h.push(s.n, s.k);
    }
  }
  return with_checksum(values_checksum(rows, frames, channels, stride), rc.finish());
}

StatusOr<std::vector<std::uint8_t>> encode_quantised(const ChannelSetup& setup, const double* rows, int frames,
                                                     int stride, SymbolLog* log) {
  const int channels = setup.channels();
  auto models = std::make_unique<ChannelModels>();
  RangeEncoder rc;
  std::vector<std::int64_t> prev(static_cast<std::size_t>(channels), 0);
  std::vector<int> prev_bucket(static_cast<std::size_t>(channels), 0);
  std::vector<double> decoded(static_cast<std::size_t>(frames) * static_cast<std::size_t>(channels));
  for (int f = 0; f < frames; ++f) {
    int frame_bucket = 0;
    for (int c = 0; c < channels; ++c) {
      const std::size_t cu = static_cast<std::size_t>(c);
      const double x = rows[static_cast<std::size_t>(f) * stride + cu] / setup.steps[cu];
      if (!(std::fabs(x) < 2.0e15)) {  // |Q| < 2^51, so |Q - Q_prev| < 2^52 (the decoder's limit)
        return step_too_fine("channel " + std::to_string(c) + " frame " + std::to_string(f) + ": the value", "2e15",
                             setup.steps[cu]);
      }
      const std::int64_t q = std::llround(x);
      const std::int64_t r = q - prev[cu];
      const int cls = setup.classes[cu];
      entropy::encode_residual(rc, models->value[cls][prev_bucket[cu]][frame_bucket], r);
      if (log) log->by_class[cls].push_back(r);
      prev[cu] = q;
      prev_bucket[cu] = bucket(r);
      frame_bucket = prev_bucket[cu];
      decoded[static_cast<std::size_t>(f) * channels + cu] = static_cast<double>(q) * setup.steps[cu];
    }
  }
  return with_checksum(values_checksum(decoded.data(), frames, channels, channels), rc.finish());
}

}  // namespace

StatusOr<std::vector<std::uint8_t>> encode_channel_segment(const ChannelSetup& setup, const double* rows, int frames,
                                                           int stride, SymbolLog* log) {
  if (setup.mode == CodingMode::kLossless) return encode_lossless(setup, rows, frames, stride, log);
  return encode_quantised(setup, rows, frames, stride, log);
}

}  // namespace motion::codecs
