// IBKF: key frames by curve simplification, PCHIP between them (ibkf.h).
#include "codecs/ibkf.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "codecs/channel_coding_shared.h"
#include "codecs/pchip.h"
#include "entropy/range_decoder.h"
#include "entropy/range_encoder.h"
#include "entropy/residual_decoder.h"
#include "entropy/residual_encoder.h"

namespace motion::codecs {
namespace {

using entropy::kResidualBuckets;
using entropy::residual_bucket;

std::size_t at(int i) { return static_cast<std::size_t>(i); }

struct KeyModels {
  entropy::ResidualModel gap[kResidualBuckets];
  entropy::ResidualModel value[kTrackClasses][kResidualBuckets][kResidualBuckets];
};

// The SymbolLog stream of the key-frame gaps (the values use their class).
constexpr int kGapStream = kTrackClasses;
// |Q| and |Q - Q_prev| stay below this (the encoder keeps |Q| < 2^51).
constexpr std::int64_t kLimit = std::int64_t{1} << 52;

// The PCHIP slopes at key i of every channel. `y` and `slopes` are frame-major
// rows of `channels` values; only the key frames' rows are read and written.
void key_slopes(const std::vector<int>& keys, int i, const double* y, int channels, double* slopes) {
  const int n = static_cast<int>(keys.size());
  const auto x = [&](int k) { return static_cast<double>(keys[at(k)]); };
  for (int c = 0; c < channels; ++c) {
    const auto yc = [&](int k) { return y[at(keys[at(k)]) * at(channels) + at(c)]; };
    slopes[at(keys[at(i)]) * at(channels) + at(c)] = pchip_slope_at(n, i, x, yc);
  }
}

// The curve of every channel at the frames strictly inside key interval i
// (keys i and i + 1), passed to emit(frame, channel, value).
template <typename Emit>
void interval_values(const std::vector<int>& keys, int i, const double* y, const double* slopes, int channels,
                     Emit emit) {
  const int a = keys[at(i)];
  const int b = keys[at(i) + 1];
  const double* ya = y + at(a) * at(channels);
  const double* yb = y + at(b) * at(channels);
  const double* da = slopes + at(a) * at(channels);
  const double* db = slopes + at(b) * at(channels);
  for (int f = a + 1; f < b; ++f) {
    for (int c = 0; c < channels; ++c) {
      emit(f, c, hermite(static_cast<double>(a), static_cast<double>(b), ya[c], yb[c], da[c], db[c], static_cast<double>(f)));
    }
  }
}

// Fills the frames between the keys of `rows` (frame-major, the key frames' rows set).
void interpolate(const std::vector<int>& keys, int frames, int channels, double* rows) {
  std::vector<double> slopes(at(frames) * at(channels), 0.0);
  for (int i = 0; i < static_cast<int>(keys.size()); ++i) key_slopes(keys, i, rows, channels, slopes.data());
  for (int i = 0; i + 1 < static_cast<int>(keys.size()); ++i) {
    interval_values(keys, i, rows, slopes.data(), channels,
                    [&](int f, int c, double v) { rows[at(f) * at(channels) + at(c)] = v; });
  }
}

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

// Pads a chunk with zero bytes to the size the reader's limit wants for its
// frames (docs/format.md 7: frames x channels <= 728 x size + 65536).
void pad_for_reader(std::vector<std::uint8_t>* chunk, int frames, int channels) {
  const std::uint64_t need = static_cast<std::uint64_t>(frames) * static_cast<std::uint64_t>(std::max(channels, 1));
  if (need <= 65536) return;
  const std::size_t min_size = static_cast<std::size_t>((need - 65536 + 727) / 728);
  if (chunk->size() < min_size) chunk->resize(min_size, 0);
}

StatusOr<std::vector<std::uint8_t>> encode_segment(const ChannelSetup& setup, const double* rows, int frames,
                                                   int stride, SymbolLog* log) {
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
        return Status(ErrorCode::kInvalidArgument, "channel " + std::to_string(c) + " frame " + std::to_string(f) +
                                                       ": value too large for step " + std::to_string(setup.steps[at(c)]));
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
  std::vector<std::uint8_t> chunk = with_checksum(values_checksum(decoded.data(), frames, channels, channels), rc.finish());
  pad_for_reader(&chunk, frames, channels);
  return chunk;
}

Status corrupt(std::size_t offset, const std::string& what) {
  return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(offset) + ": " + what);
}

Status truncated(std::size_t offset) {
  return Status(ErrorCode::kTruncated,
                "stream offset " + std::to_string(offset) + ": truncated: the segment's coded data ends early");
}

// Reads the gaps: keys from frame 0 until the segment's last frame.
Status decode_keys(entropy::RangeDecoder& rc, KeyModels& models, int frames, std::size_t base, std::size_t size,
                   std::vector<int>* keys) {
  keys->assign(1, 0);
  int gap_bucket = 0;
  while (keys->back() < frames - 1) {
    const std::int64_t gap = entropy::decode_residual(rc, models.gap[gap_bucket]);
    if (rc.overrun()) return truncated(base + size);
    if (gap < 0 || gap > frames - 2 - keys->back()) {
      return corrupt(base, "key-frame gap " + std::to_string(gap) + " after frame " + std::to_string(keys->back()) +
                               " leaves the segment's " + std::to_string(frames) + " frames");
    }
    keys->push_back(keys->back() + static_cast<int>(gap) + 1);
    gap_bucket = residual_bucket(gap);
  }
  return Status();
}

struct LossyChunk {
  ChannelSetup setup;
  int frames = 0;
  std::size_t base = 0;  // the chunk's offset in the stream
};

StatusOr<LossyChunk> lossy_chunk(const stream::StreamHeader& header, std::size_t index, std::size_t size) {
  if (header.mode == CodingMode::kLossless) {
    return Status(ErrorCode::kInvalidArgument, "a lossless IBKF stream has no key frames");
  }
  LossyChunk out;
  MOTION_ASSIGN_OR_RETURN(out.setup, channel_setup_from_params(header, "IBKF"));
  const stream::ChunkEntry& c = header.chunks[index];
  out.frames = static_cast<int>(c.frames);
  out.base = static_cast<std::size_t>(c.offset);
  if (out.frames < 1) return corrupt(out.base, "a segment of no frames");
  if (size < 4) return Status(ErrorCode::kTruncated, "stream offset " + std::to_string(out.base + size) + ": truncated segment");
  return out;
}

}  // namespace

StatusOr<EncodedStream> encode_ibkf(const Clip& clip, stream::StreamHeader header, const std::vector<int>* given) {
  if (header.mode == CodingMode::kLossless) return encode_spblf(clip, std::move(header));
  return encode_channel_codec(clip, std::move(header), given, "IBKF", encode_segment);
}

Status decode_ibkf_chunk(const stream::StreamHeader& header, std::size_t index, const std::uint8_t* data,
                         std::size_t size, double* rows) {
  if (header.mode == CodingMode::kLossless) return decode_spblf_chunk(header, index, data, size, rows);
  MOTION_ASSIGN_OR_RETURN(const LossyChunk chunk, lossy_chunk(header, index, size));
  const ChannelSetup& setup = chunk.setup;
  const int channels = setup.channels();
  const std::size_t base = chunk.base + 4;
  entropy::RangeDecoder rc(data + 4, size - 4);
  auto models = std::make_unique<KeyModels>();
  std::vector<int> keys;
  MOTION_RETURN_IF_ERROR(decode_keys(rc, *models, chunk.frames, base, size - 4, &keys));
  std::vector<std::int64_t> prev(at(channels), 0);
  std::vector<int> prev_bucket(at(channels), 0);
  for (int key : keys) {
    int frame_bucket = 0;
    double* row = rows + at(key) * at(channels);
    for (int c = 0; c < channels; ++c) {
      const int cls = setup.classes[at(c)];
      const std::int64_t r = entropy::decode_residual(rc, models->value[cls][prev_bucket[at(c)]][frame_bucket]);
      if (r > kLimit || r < -kLimit) return corrupt(base, "key value residual out of range");
      const std::int64_t v = prev[at(c)] + r;
      if (v > kLimit || v < -kLimit) return corrupt(base, "quantised key value out of range");
      row[c] = static_cast<double>(v) * setup.steps[at(c)];
      prev[at(c)] = v;
      prev_bucket[at(c)] = residual_bucket(r);
      frame_bucket = prev_bucket[at(c)];
    }
    if (rc.overrun()) return truncated(base + size - 4);
  }
  interpolate(keys, chunk.frames, channels, rows);
  if (values_checksum(rows, chunk.frames, channels, channels) != chunk_checksum(data)) {
    return Status(ErrorCode::kChecksum, "stream offset " + std::to_string(chunk.base) +
                                            ": decoded values differ from the encoder's (checksum mismatch)");
  }
  return Status();
}

StatusOr<std::vector<int>> ibkf_chunk_keys(const stream::StreamHeader& header, std::size_t index,
                                           const std::uint8_t* data, std::size_t size) {
  MOTION_ASSIGN_OR_RETURN(const LossyChunk chunk, lossy_chunk(header, index, size));
  entropy::RangeDecoder rc(data + 4, size - 4);
  auto models = std::make_unique<KeyModels>();
  std::vector<int> keys;
  MOTION_RETURN_IF_ERROR(decode_keys(rc, *models, chunk.frames, chunk.base + 4, size - 4, &keys));
  return keys;
}

}  // namespace motion::codecs
