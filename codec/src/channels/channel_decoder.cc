#include "channels/channel_decoder.h"

#include <bit>
#include <memory>
#include <string>
#include <vector>

#include "channels/lossless_contexts.h"
#include "core/work_budget.h"
#include "entropy/range_decoder.h"
#include "entropy/rans_decoder.h"
#include "entropy/residual_decoder.h"
#include "quant/decimal.h"
#include "stream/stream_header.h"

namespace motion::codecs {
namespace {

using entropy::RangeDecoder;

Status corrupt(std::size_t base, const std::string& what) {
  return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(base) + ": " + what);
}

// Residuals beyond this are corrupt: predictions stay within 7 x 2^58, values within 2^53.
constexpr std::int64_t kResidualLimit = std::int64_t{1} << 61;

Status finish(const RangeDecoder& rc, std::size_t base, std::size_t size) {
  if (rc.overrun()) {
    return Status(ErrorCode::kTruncated,
                  "stream offset " + std::to_string(base + size) + ": truncated: the segment's coded data ends early");
  }
  return Status();
}

// The decisions of 7.2 from coder 0: the adaptive models of ChannelModels.
class RangeSource {
 public:
  RangeSource(const std::uint8_t* data, std::size_t size, std::size_t base)
      : rc_(data, size), models_(std::make_unique<ChannelModels>()), base_(base), size_(size) {}
  int plan_mode() { return rc_.decode_bit(models_->plan_mode); }
  std::int64_t plan_scale() { return entropy::decode_residual(rc_, models_->plan_scale); }
  int plan_order(int i) { return rc_.decode_bit(models_->plan_order[i]); }
  std::int64_t exceptions() { return entropy::decode_residual(rc_, models_->exceptions); }
  std::uint64_t word() { return rc_.decode_direct(32); }
  std::int64_t scale(int cls) { return entropy::decode_residual(rc_, models_->scale[cls]); }
  std::int64_t value(int cls, int b_prev, int b_left) {
    return entropy::decode_residual(rc_, models_->value[cls][b_prev][b_left]);
  }
  int negative_zero(int cls) { return rc_.decode_bit(models_->negative_zero[cls]); }
  // True once the data is known to be bad; end() says why.
  bool bad() const { return rc_.overrun(); }
  Status end() const { return finish(rc_, base_, size_); }

 private:
  RangeDecoder rc_;
  std::unique_ptr<ChannelModels> models_;
  std::size_t base_;
  std::size_t size_;
};

// The same decisions from coder 1 (docs/format.md 15.4).
class RansSource {
 public:
  Status open(const std::uint8_t* data, std::size_t size, std::size_t base) {
    return rans_.open(data, size, base, kLosslessRansContexts, entropy::kRansLengthAlphabet, lossless_symbol_limits());
  }
  int plan_mode() { return rans_.symbol(kLosslessPlanMode) == 1; }
  std::int64_t plan_scale() { return rans_.length_residual(kLosslessPlanScale); }
  int plan_order(int i) { return rans_.symbol(kLosslessPlanOrder + i) == 1; }
  std::int64_t exceptions() { return rans_.length_residual(kLosslessExceptions); }
  std::uint64_t word() { return rans_.raw_bits(32); }
  std::int64_t scale(int cls) { return rans_.length_residual(kLosslessScale + cls); }
  std::int64_t value(int cls, int b_prev, int) { return rans_.length_residual(lossless_value_context(cls, b_prev)); }
  int negative_zero(int cls) { return rans_.symbol(kLosslessNegativeZero + cls) == 1; }
  bool bad() const { return rans_.failed(); }
  Status end() const { return rans_.finish(); }

 private:
  entropy::RansDecoder rans_;
};

template <typename Source>
Status decode_lossless(Source& src, const ChannelSetup& setup, std::size_t size, std::size_t base, int frames,
                       int stride, double* rows) {
  const int channels = setup.channels();
  std::vector<LosslessPlan> plans(static_cast<std::size_t>(channels));
  std::int64_t prev_scale = 0;
  for (LosslessPlan& p : plans) {
    p.mode = src.plan_mode() ? DecimalMode::kRelative : DecimalMode::kFixed;
    const std::int64_t ds = src.plan_scale();
    if (ds < -64 || ds > 64) return corrupt(base, "channel plan scale step " + std::to_string(ds) + " out of range");
    const std::int64_t scale = prev_scale + ds;
    const std::int64_t limit = p.mode == DecimalMode::kFixed ? quant::kMaxScale : 17;
    if (scale < (p.mode == DecimalMode::kFixed ? 0 : 1) || scale > limit) {
      return corrupt(base, "channel plan has scale " + std::to_string(scale));
    }
    prev_scale = scale;
    p.scale = static_cast<int>(scale);
    p.order = src.plan_order(0);
    if (p.order == 1) p.order += src.plan_order(1);
    const std::size_t c = static_cast<std::size_t>(&p - plans.data());
    if (p.order == 2 && setup.triple_of[c] >= 0) p.order += src.plan_order(2);
    if (src.bad()) return src.end();
  }
  std::vector<bool> wanted(setup.triples.size(), false);
  for (std::size_t c = 0; c < plans.size(); ++c) {
    if (plans[c].order == kRotationOrder) wanted[static_cast<std::size_t>(setup.triple_of[c])] = true;
  }
  TriplePredictors predictors;
  const std::int64_t total = static_cast<std::int64_t>(frames) * channels;
  const std::int64_t count = src.exceptions();
  if (count < 0 || count > total) return corrupt(base, "exception count " + std::to_string(count) + " out of range");
  // An exception costs at least 64 coded bits: a count the chunk cannot hold is corrupt.
  if (static_cast<std::uint64_t>(count) > size / 8 + 1) return corrupt(base, "exception count exceeds the chunk");
  std::vector<std::int64_t> ex_index(static_cast<std::size_t>(count));
  std::vector<double> ex_value(static_cast<std::size_t>(count));
  std::int64_t last = -1;
  for (std::int64_t i = 0; i < count; ++i) {
    const std::int64_t gap = src.exceptions();
    if (gap < 0 || gap > total - last - 2) return corrupt(base, "exception index out of range");
    last += gap + 1;
    ex_index[static_cast<std::size_t>(i)] = last;
    const std::uint64_t hi = src.word();
    const std::uint64_t lo = src.word();
    ex_value[static_cast<std::size_t>(i)] = std::bit_cast<double>((hi << 32) | lo);
    if (src.bad()) return src.end();
  }
  std::vector<History> hist(static_cast<std::size_t>(channels));
  std::vector<int> prev_bucket(static_cast<std::size_t>(channels), 0);
  for (int c = 0; c < channels; ++c) {
    const LosslessPlan& pl = plans[static_cast<std::size_t>(c)];
    hist[static_cast<std::size_t>(c)].last_scale = pl.mode == DecimalMode::kFixed ? pl.scale : pl.scale - 1;
  }
  std::size_t next_ex = 0;
  std::int64_t index = 0;
  for (int f = 0; f < frames; ++f) {
    int frame_bucket = 0;
    double* row = rows + static_cast<std::size_t>(f) * stride;
    if (f >= 2) predictors.begin(setup, rows, f, stride, wanted);
    for (int c = 0; c < channels; ++c, ++index) {
      const std::size_t cu = static_cast<std::size_t>(c);
      History& h = hist[cu];
      if (next_ex < ex_index.size() && ex_index[next_ex] == index) {
        row[cu] = ex_value[next_ex++];
        h.push(exception_history_value(row[cu], h.last_scale), h.last_scale);
        continue;
      }
      const LosslessPlan& pl = plans[cu];
      const int cls = setup.classes[cu];
      int k = pl.scale;
      if (pl.mode == DecimalMode::kRelative) {
        const std::int64_t dk = src.scale(cls);
        if (dk < -64 || dk > 64) return corrupt(base, "decimal scale step " + std::to_string(dk) + " out of range");
        const std::int64_t kk = h.last_scale + dk;
        if (kk < 0 || kk > quant::kMaxScale)
          return corrupt(base, "decimal scale " + std::to_string(kk) + " out of range");
        k = static_cast<int>(kk);
      }
      const std::int64_t r = src.value(cls, prev_bucket[cu], frame_bucket);
      if (r > kResidualLimit || r < -kResidualLimit) return corrupt(base, "residual out of range");
      double rotation = 0.0;
      if (f >= 2 && pl.order == kRotationOrder) rotation = predictors.prediction(setup, c, row);
      const std::int64_t n = predict_value(h, k, pl.order, f >= 2 ? &rotation : nullptr) + r;
      if (n >= quant::kMaxExact || n <= -quant::kMaxExact) return corrupt(base, "decoded value out of range");
      row[cu] = quant::from_scaled(n, k);
      if (n == 0 && src.negative_zero(cls)) row[cu] = -0.0;
      prev_bucket[cu] = entropy::residual_bucket(r);
      frame_bucket = prev_bucket[cu];
      h.push(n, k);
    }
    if (src.bad()) return src.end();
    MOTION_RETURN_IF_ERROR(core::poll_interrupt(static_cast<std::uint64_t>(channels)));
  }
  return src.end();
}

Status decode_quantised(const ChannelSetup& setup, const std::uint8_t* data, std::size_t size, std::size_t base,
                        int frames, int stride, double* rows) {
  const int channels = setup.channels();
  auto models = std::make_unique<ChannelModels>();
  RangeDecoder rc(data, size);
  std::vector<std::int64_t> prev(static_cast<std::size_t>(channels), 0);
  std::vector<int> prev_bucket(static_cast<std::size_t>(channels), 0);
  constexpr std::int64_t kLimit = std::int64_t{1} << 52;
  for (int f = 0; f < frames; ++f) {
    int frame_bucket = 0;
    double* row = rows + static_cast<std::size_t>(f) * stride;
    for (int c = 0; c < channels; ++c) {
      const std::size_t cu = static_cast<std::size_t>(c);
      const int cls = setup.classes[cu];
      const std::int64_t r = entropy::decode_residual(rc, models->value[cls][prev_bucket[cu]][frame_bucket]);
      if (r > kLimit || r < -kLimit) return corrupt(base, "residual out of range");
      const std::int64_t q = prev[cu] + r;
      if (q > kLimit || q < -kLimit) return corrupt(base, "quantised value out of range");
      row[cu] = static_cast<double>(q) * setup.steps[cu];
      prev[cu] = q;
      prev_bucket[cu] = entropy::residual_bucket(r);
      frame_bucket = prev_bucket[cu];
    }
    if (rc.overrun()) return finish(rc, base, size);
    MOTION_RETURN_IF_ERROR(core::poll_interrupt(static_cast<std::uint64_t>(channels)));
  }
  return finish(rc, base, size);
}

}  // namespace

Status decode_channel_segment(const ChannelSetup& setup, const std::uint8_t* data, std::size_t size, std::size_t base,
                              int frames, int stride, double* rows, std::uint8_t coder) {
  if (size < 4)
    return Status(ErrorCode::kTruncated, "stream offset " + std::to_string(base + size) + ": truncated segment");
  const std::uint32_t expected = chunk_checksum(data);
  Status s;
  if (setup.mode != CodingMode::kLossless) {
    s = decode_quantised(setup, data + 4, size - 4, base + 4, frames, stride, rows);
  } else if (coder == stream::kCoderRans) {
    RansSource src;
    s = src.open(data + 4, size - 4, base + 4);
    if (s.ok()) s = decode_lossless(src, setup, size - 4, base + 4, frames, stride, rows);
    if (!s.ok() && src.bad()) s = src.end();  // the coder's own reason
  } else {
    RangeSource src(data + 4, size - 4, base + 4);
    s = decode_lossless(src, setup, size - 4, base + 4, frames, stride, rows);
  }
  MOTION_RETURN_IF_ERROR(s);
  if (values_checksum(rows, frames, setup.channels(), stride) != expected) {
    return Status(ErrorCode::kChecksum, "stream offset " + std::to_string(base) +
                                            ": decoded values differ from the encoder's (checksum mismatch)");
  }
  return Status();
}

}  // namespace motion::codecs
