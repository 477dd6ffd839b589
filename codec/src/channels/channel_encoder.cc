#include "channels/channel_encoder.h"

#include <bit>
#include <cmath>
#include <memory>

#include "channels/lossless_contexts.h"
#include "codecs/encoded_stream.h"
#include "entropy/range_encoder.h"
#include "entropy/rans_encoder.h"
#include "entropy/residual_encoder.h"
#include "quant/decimal.h"
#include "quant/step_too_fine.h"
#include "stream/stream_header.h"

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

// The decisions of 7.2 to coder 0: the adaptive models of ChannelModels.
class RangeSink {
 public:
  RangeSink() : models_(std::make_unique<ChannelModels>()) {}
  void plan_mode(int bit) { rc_.encode_bit(models_->plan_mode, bit); }
  void plan_scale(std::int64_t r) { entropy::encode_residual(rc_, models_->plan_scale, r); }
  void plan_order(int i, int bit) { rc_.encode_bit(models_->plan_order[i], bit); }
  void exceptions(std::int64_t r) { entropy::encode_residual(rc_, models_->exceptions, r); }
  void word(std::uint32_t w) { rc_.encode_direct(w, 32); }
  void scale(int cls, std::int64_t r) { entropy::encode_residual(rc_, models_->scale[cls], r); }
  void value(int cls, int b_prev, int b_left, std::int64_t r) {
    entropy::encode_residual(rc_, models_->value[cls][b_prev][b_left], r);
  }
  void negative_zero(int cls, int bit) { rc_.encode_bit(models_->negative_zero[cls], bit); }
  std::vector<std::uint8_t> finish() { return rc_.finish(); }

 private:
  RangeEncoder rc_;
  std::unique_ptr<ChannelModels> models_;
};

// The same decisions to coder 1 (docs/format.md 15.4).
class RansSink {
 public:
  void plan_mode(int bit) { rans_.symbol(kLosslessPlanMode, bit); }
  void plan_scale(std::int64_t r) { rans_.length_residual(kLosslessPlanScale, r); }
  void plan_order(int i, int bit) { rans_.symbol(kLosslessPlanOrder + i, bit); }
  void exceptions(std::int64_t r) { rans_.length_residual(kLosslessExceptions, r); }
  void word(std::uint32_t w) { rans_.raw(w, 32); }
  void scale(int cls, std::int64_t r) { rans_.length_residual(kLosslessScale + cls, r); }
  void value(int cls, int b_prev, int, std::int64_t r) {
    rans_.length_residual(lossless_value_context(cls, b_prev), r);
  }
  void negative_zero(int cls, int bit) { rans_.symbol(kLosslessNegativeZero + cls, bit); }
  std::vector<std::uint8_t> finish() { return rans_.finish(); }

 private:
  entropy::RansEncoder rans_{kLosslessRansContexts};
};

// What the encoder decides for a lossless segment before coding it.
struct LosslessSegment {
  std::vector<std::vector<double>> rotation;  // per channel: rotation-space predictions per frame (triples)
  std::vector<ChannelPlanChoice> plans;
  std::vector<std::int64_t> exception_index;  // frame-major
};

LosslessSegment plan_lossless(const ChannelSetup& setup, const double* rows, int frames, int stride) {
  const int channels = setup.channels();
  LosslessSegment seg;
  seg.rotation.resize(static_cast<std::size_t>(channels));
  {
    const std::vector<bool> all(setup.triples.size(), true);
    TriplePredictors predictors;
    for (int c = 0; c < channels; ++c) {
      if (setup.triple_of[static_cast<std::size_t>(c)] >= 0)
        seg.rotation[static_cast<std::size_t>(c)].assign(static_cast<std::size_t>(frames), 0.0);
    }
    for (int f = 2; f < frames; ++f) {
      predictors.begin(setup, rows, f, stride, all);
      const double* row = rows + static_cast<std::size_t>(f) * stride;
      for (int c = 0; c < channels; ++c) {
        std::vector<double>& r = seg.rotation[static_cast<std::size_t>(c)];
        if (!r.empty()) r[static_cast<std::size_t>(f)] = predictors.prediction(setup, c, row);
      }
    }
  }
  seg.plans.resize(static_cast<std::size_t>(channels));
  for (int c = 0; c < channels; ++c) {
    seg.plans[static_cast<std::size_t>(c)] =
        choose_plan(rows, frames, stride, c, seg.rotation[static_cast<std::size_t>(c)]);
  }
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < channels; ++c) {
      if (seg.plans[static_cast<std::size_t>(c)].values[static_cast<std::size_t>(f)].exception) {
        seg.exception_index.push_back(static_cast<std::int64_t>(f) * channels + c);
      }
    }
  }
  return seg;
}

// Codes a planned segment's decisions, in the order of docs/format.md 7.2, to `out`.
template <typename Sink>
void emit_lossless(const ChannelSetup& setup, const LosslessSegment& seg, const double* rows, int frames, int stride,
                   SymbolLog* log, Sink& out) {
  const int channels = setup.channels();
  int prev_scale = 0;
  for (int c = 0; c < channels; ++c) {
    const LosslessPlan& p = seg.plans[static_cast<std::size_t>(c)].plan;
    out.plan_mode(p.mode == DecimalMode::kRelative ? 1 : 0);
    out.plan_scale(p.scale - prev_scale);
    prev_scale = p.scale;
    out.plan_order(0, p.order >= 1 ? 1 : 0);
    if (p.order >= 1) out.plan_order(1, p.order >= 2 ? 1 : 0);
    if (p.order >= 2 && setup.triple_of[static_cast<std::size_t>(c)] >= 0) {
      out.plan_order(2, p.order == kRotationOrder ? 1 : 0);
    }
  }
  // Exceptions, frame-major index order, raw 64-bit values.
  out.exceptions(static_cast<std::int64_t>(seg.exception_index.size()));
  std::int64_t last = -1;
  for (std::int64_t idx : seg.exception_index) {
    out.exceptions(idx - last - 1);
    last = idx;
    const double v = rows[static_cast<std::size_t>(idx / channels) * stride + static_cast<std::size_t>(idx % channels)];
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
    out.word(static_cast<std::uint32_t>(bits >> 32));
    out.word(static_cast<std::uint32_t>(bits));
  }
  std::vector<History> hist(static_cast<std::size_t>(channels));
  std::vector<int> prev_bucket(static_cast<std::size_t>(channels), 0);
  for (int c = 0; c < channels; ++c) {
    const LosslessPlan& pl = seg.plans[static_cast<std::size_t>(c)].plan;
    hist[static_cast<std::size_t>(c)].last_scale = pl.mode == DecimalMode::kFixed ? pl.scale : pl.scale - 1;
  }
  for (int f = 0; f < frames; ++f) {
    int frame_bucket = 0;
    for (int c = 0; c < channels; ++c) {
      const std::size_t cu = static_cast<std::size_t>(c);
      const LosslessPlan& pl = seg.plans[cu].plan;
      const Scaled& s = seg.plans[cu].values[static_cast<std::size_t>(f)];
      History& h = hist[cu];
      const int cls = setup.classes[cu];
      if (s.exception) {
        h.push(exception_history_value(rows[static_cast<std::size_t>(f) * stride + cu], h.last_scale), h.last_scale);
        continue;
      }
      if (pl.mode == DecimalMode::kRelative) out.scale(cls, s.k - h.last_scale);
      const std::vector<double>& rotation = seg.rotation[cu];
      const double* rot = f >= 2 && !rotation.empty() ? &rotation[static_cast<std::size_t>(f)] : nullptr;
      const std::int64_t r = s.n - predict_value(h, s.k, pl.order, rot);
      out.value(cls, prev_bucket[cu], frame_bucket, r);
      if (s.n == 0) out.negative_zero(cls, s.negative_zero ? 1 : 0);
      if (log) log->by_class[cls].push_back(r);
      prev_bucket[cu] = bucket(r);
      frame_bucket = prev_bucket[cu];
      h.push(s.n, s.k);
    }
  }
}

// Coder 0, or coder 1 when it is smaller (or always, favouring decoding speed).
StatusOr<CodedChunk> encode_lossless(const ChannelSetup& setup, const double* rows, int frames, int stride,
                                     SymbolLog* log) {
  const LosslessSegment seg = plan_lossless(setup, rows, frames, stride);
  const std::uint32_t crc = values_checksum(rows, frames, setup.channels(), stride);
  CodedChunk out;  // coder 1's bytes, without the checksum
  if (setup.lossless_coder != LosslessCoder::kRange) {
    RansSink rans;
    emit_lossless(setup, seg, rows, frames, stride, log, rans);
    out.bytes = rans.finish();
    out.coder = stream::kCoderRans;
    if (setup.lossless_coder == LosslessCoder::kRans) {
      out.bytes = with_checksum(crc, out.bytes);
      pad_for_reader(&out.bytes, frames, setup.channels());
      return out;
    }
    log = nullptr;  // logged once
  }
  RangeSink range;
  emit_lossless(setup, seg, rows, frames, stride, log, range);
  std::vector<std::uint8_t> bytes = range.finish();
  std::vector<std::uint8_t> range_chunk = with_checksum(crc, bytes);
  if (out.coder == stream::kCoderRans) {
    std::vector<std::uint8_t> rans_chunk = with_checksum(crc, out.bytes);
    pad_for_reader(&rans_chunk, frames, setup.channels());
    if (rans_chunk.size() < range_chunk.size()) return CodedChunk{std::move(rans_chunk), stream::kCoderRans};
  }
  return CodedChunk{std::move(range_chunk), stream::kCoderRange};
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

StatusOr<CodedChunk> encode_channel_segment(const ChannelSetup& setup, const double* rows, int frames, int stride,
                                            SymbolLog* log) {
  if (setup.mode == CodingMode::kLossless) return encode_lossless(setup, rows, frames, stride, log);
  MOTION_ASSIGN_OR_RETURN(std::vector<std::uint8_t> bytes, encode_quantised(setup, rows, frames, stride, log));
  return CodedChunk{std::move(bytes), stream::kCoderRange};
}

}  // namespace motion::codecs
