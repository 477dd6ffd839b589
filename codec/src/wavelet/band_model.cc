#include "wavelet/band_model.h"

#include <algorithm>
#include <cmath>

#include "quant/step_too_fine.h"
#include "stream/chunk_framing.h"
#include "wavelet/cdf97.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

}  // namespace

int parent_class(const WaveletSegment& ws, int b, const std::vector<std::int64_t>& q, int k) {
  if (b < 2) return 0;
  const int pk = std::min(k / 2, ws.band_size[at(b - 1)] - 1);
  return std::min(entropy::residual_bucket(q[at(ws.band_start[at(b - 1)] + pk)]), kParentClasses - 1);
}

namespace {

bool is_significant(const WaveletSegment& ws, int b, const std::vector<std::int64_t>& earlier, int k) {
  return earlier[at(ws.band_start[at(b)] + k)] != 0;
}

}  // namespace

std::pair<int, int> wavelet_range_model(const WaveletSegment& ws, int b, const std::vector<std::int64_t>& q,
                                        const std::vector<std::int64_t>* earlier, int k, int prev) {
  if (!earlier) return {prev, parent_class(ws, b, q, k)};
  if (is_significant(ws, b, *earlier, k)) return {0, 2};
  return {prev, std::min(parent_class(ws, b, q, k), 1)};
}

int wavelet_chunk_rans_context(const WaveletSegment& ws, int b, int klass, const std::vector<std::int64_t>* earlier,
                               int k, int prev) {
  if (!earlier) return wavelet_rans_context(klass, prev);
  if (is_significant(ws, b, *earlier, k)) return klass * 3 + 2;
  return klass * 3 + (prev == 0 ? 0 : 1);
}

// The band a chunk holds, or -1.
int band_of_chunk(const WaveletSegment& ws, int level) {
  if (level == ws.stream_levels) return 0;
  if (level < ws.levels) return ws.levels - level;
  return -1;
}

int WaveletSegment::frames_at(int level) const {
  const std::int64_t stride = std::int64_t{1} << level;
  return static_cast<int>((frames + stride - 1) / stride);
}

WaveletSegment wavelet_segment(int frames, int stream_levels) {
  WaveletSegment ws;
  ws.frames = frames;
  ws.stream_levels = stream_levels;
  ws.levels = std::min(stream_levels, wavelet::max_levels(frames));
  ws.band_size = wavelet::band_sizes(frames, ws.levels);
  int start = 0;
  for (int s : ws.band_size) {
    ws.band_start.push_back(start);
    start += s;
  }
  // Band gains: the norm of the synthesis of a unit coefficient mid-band.
  std::vector<double> x;
  for (std::size_t b = 0; b < ws.band_size.size(); ++b) {
    x.assign(at(frames), 0.0);
    x[at(ws.band_start[b] + ws.band_size[b] / 2)] = 1.0;
    wavelet::cdf97_inverse(x, ws.levels);
    double sum = 0.0;
    for (double v : x) sum += v * v;
    ws.gain.push_back(std::sqrt(sum));
  }
  // Supports: the approximation coefficient k of level K sits at frame k 2^K and
  // reaches 3 (2^K - 1) frames either side; the detail coefficient k of level l
  // sits at (2k + 1) 2^(l-1) and reaches 4 2^(l-1) + 3 (2^(l-1) - 1).
  ws.support_lo.resize(at(frames));
  ws.support_hi.resize(at(frames));
  for (std::size_t b = 0; b < ws.band_size.size(); ++b) {
    for (int k = 0; k < ws.band_size[b]; ++k) {
      std::int64_t centre = 0;
      std::int64_t reach = 0;
      if (b == 0) {
        centre = std::int64_t{k} << ws.levels;
        reach = 3 * ((std::int64_t{1} << ws.levels) - 1);
      } else {
        const int l = ws.levels - static_cast<int>(b) + 1;
        const std::int64_t half = std::int64_t{1} << (l - 1);
        centre = (2 * std::int64_t{k} + 1) * half;
        reach = 4 * half + 3 * (half - 1);
      }
      const std::size_t i = at(ws.band_start[b] + k);
      ws.support_lo[i] = static_cast<int>(std::max<std::int64_t>(0, centre - reach));
      ws.support_hi[i] = static_cast<int>(std::min<std::int64_t>(frames - 1, centre + reach));
    }
  }
  return ws;
}

std::vector<bool> roi_coefficients(const WaveletSegment& ws, const std::vector<std::pair<int, int>>& frames) {
  std::vector<bool> roi(at(ws.frames), false);
  for (int i = 0; i < ws.frames; ++i) {
    for (const auto& [a, b] : frames) {
      if (ws.support_lo[at(i)] <= b && ws.support_hi[at(i)] >= a) roi[at(i)] = true;
    }
  }
  return roi;
}

namespace {

// Steps of every coefficient (the band lookup done once per band).
std::vector<double> coefficient_steps(const WaveletSegment& ws, const WaveletTrack& track,
                                      const std::vector<bool>& roi_frames, int shift) {
  std::vector<double> steps(at(ws.frames));
  for (std::size_t b = 0; b < ws.band_size.size(); ++b) {
    const double base = track.step / ws.gain[b];
    const double fine = std::ldexp(base, -shift);
    for (int k = 0; k < ws.band_size[b]; ++k) {
      const int i = ws.band_start[b] + k;
      steps[at(i)] = track.roi || (!roi_frames.empty() && roi_frames[at(i)]) ? fine : base;
    }
  }
  return steps;
}

}  // namespace

StatusOr<std::vector<std::int64_t>> quantize_track(const WaveletSegment& ws, const WaveletTrack& track,
                                                   const std::vector<bool>& roi_frames, int shift,
                                                   std::vector<double> signal) {
  wavelet::cdf97_forward(signal, ws.levels);
  const std::vector<double> steps = coefficient_steps(ws, track, roi_frames, shift);
  std::vector<std::int64_t> q(at(ws.frames));
  for (int i = 0; i < ws.frames; ++i) {
    const double x = signal[at(i)] / steps[at(i)];
    if (!(std::fabs(x) < 0x1p48)) return step_too_fine("a wavelet coefficient", "2^48", steps[at(i)]);
    q[at(i)] = std::llround(x);
  }
  return q;
}

std::vector<std::vector<double>> reconstruct_track(const WaveletSegment& ws, const WaveletTrack& track,
                                                   const std::vector<bool>& roi_frames, int shift,
                                                   const std::vector<std::int64_t>& q, int lowest) {
  const std::vector<double> steps = coefficient_steps(ws, track, roi_frames, shift);
  std::vector<double> c(at(ws.frames), 0.0);
  for (std::size_t b = 0; b < ws.band_size.size(); ++b) {
    if (ws.chunk_level(static_cast<int>(b)) < lowest) continue;
    for (int k = 0; k < ws.band_size[b]; ++k) {
      const std::size_t i = at(ws.band_start[b] + k);
      c[i] = static_cast<double>(q[i]) * steps[i];
    }
  }
  std::vector<std::vector<double>> out(at(ws.stream_levels - lowest + 1));
  for (int l = ws.stream_levels; l >= lowest && l >= ws.levels; --l) {
    const int stride = 1 << (l - ws.levels);
    std::vector<double>& s = out[at(l - lowest)];
    for (int k = 0; k < ws.band_size[0]; k += stride) s.push_back(c[at(k)]);
  }
  std::vector<double> tmp;
  for (int l = ws.levels - 1; l >= lowest; --l) {
    const int n = ws.frames_at(l);
    wavelet::cdf97_inverse_level(c.data(), n, tmp);
    out[at(l - lowest)].assign(c.begin(), c.begin() + n);
  }
  return out;
}

std::uint32_t signals_checksum(const std::vector<const std::vector<double>*>& signals) {
  std::uint32_t crc = 0;
  for (const std::vector<double>* s : signals) crc = values_checksum(s->data(), static_cast<int>(s->size()), 1, 1, crc);
  return crc;
}

}  // namespace motion::codecs
