// Internal: coding a segment's track signals (one value per frame) by the
// CDF 9/7 transform, the part FKBC and DWT share (docs/codecs.md).
//
// A segment of n frames is transformed with K_s = min(K, floor(log2 n))
// levels (K: the stream's level count). Its bands, coarsest first, are
// approx(K_s), detail(K_s), ..., detail(1). The stream holds K + 1 chunks per
// segment, one per level l = K..0: chunk K holds every track's approx(K_s)
// coefficients, chunk l < K_s holds detail(l + 1), and chunks K_s <= l < K of a
// short segment hold no coefficients. A decode at level L reads chunks K..L.
//
// Quantisation: coefficient i of band b of a track with step q is coded as
// round(c / s_i) with s_i = q / g_b / 2^(shift if i is in the ROI), where g_b is
// the L2 norm of band b's synthesis basis: each band then adds the error a
// step-q quantiser of the samples would. The ROI (max-shift) covers every
// coefficient of an ROI track, and the coefficients whose synthesis support
// meets an ROI frame range.
//
// Chunk bytes: u32 checksum of the level-l signals of all tracks (the
// approximation at level l, track after track), then range-coder data: per
// track in order, the chunk's coefficients, each a residual (residual_model.h)
// in a model chosen by the track's class, the band and the previous
// coefficient's magnitude.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "entropy/residual_model.h"
#include "motion/status.h"

namespace motion::codecs {

inline constexpr int kWaveletTrackClasses = 4;
// The largest magnitude of a decoded coefficient and of a residual (coefficients
// are below 2^48, their differences below 2^49).
inline constexpr std::int64_t kWaveletCoefficientLimit =
    std::int64_t{1} << 50;  // chosen by the codec: e.g. positions, Euler, directions, twists

struct WaveletSegment {
  int frames = 0;
  int levels = 0;               // K_s, applied to this segment
  int stream_levels = 0;        // K
  std::vector<int> band_start;  // coarsest first
  std::vector<int> band_size;
  std::vector<double> gain;     // synthesis L2 norm of each band's basis functions
  std::vector<int> support_lo;  // per coefficient: the first and last frame its synthesis basis reaches
  std::vector<int> support_hi;

  // The chunk level that holds band b.
  int chunk_level(int b) const { return b == 0 ? stream_levels : levels - b; }
  // Frames of the signal at level l: ceil(n / 2^l).
  int frames_at(int level) const;
};

WaveletSegment wavelet_segment(int frames, int stream_levels);

// What the coder needs to know of one track.
struct WaveletTrack {
  int klass = 0;      // 0 .. kWaveletTrackClasses - 1
  double step = 1.0;  // the sample-domain step
  bool roi = false;   // every coefficient in the ROI
};

// Per-coefficient ROI flags from segment-local frame ranges (inclusive).
std::vector<bool> roi_coefficients(const WaveletSegment& ws, const std::vector<std::pair<int, int>>& frames);

// Transforms and quantises `signal` (ws.frames samples); returns the integer
// coefficients. Fails when a coefficient is too large for the step.
StatusOr<std::vector<std::int64_t>> quantize_track(const WaveletSegment& ws, const WaveletTrack& track,
                                                   const std::vector<bool>& roi_frames, int shift,
                                                   std::vector<double> signal);

// The track's signals at levels ws.stream_levels .. `lowest` (index l - lowest
// holds level l's ws.frames_at(l) samples) from its integer coefficients; only
// the bands of chunks >= `lowest` are used.
std::vector<std::vector<double>> reconstruct_track(const WaveletSegment& ws, const WaveletTrack& track,
                                                   const std::vector<bool>& roi_frames, int shift,
                                                   const std::vector<std::int64_t>& q, int lowest);

// The coefficient contexts (docs/format.md): a chunk holds one band, and its
// models are fresh per chunk, so the band needs no context.
inline constexpr int kParentClasses = 3;
struct WaveletModels {
  entropy::ResidualModel m[kWaveletTrackClasses][entropy::kResidualBuckets][kParentClasses];
};

// Coder 1 (docs/format.md 15.2): one table per (track class, magnitude group
// of the previous residual in the track: bucket 0, 1..2, 3..5).
inline constexpr int kWaveletRansContexts = kWaveletTrackClasses * 3;
inline int wavelet_rans_context(int klass, int prev_bucket) {
  return klass * 3 + (prev_bucket == 0 ? 0 : (prev_bucket <= 2 ? 1 : 2));
}

// Refinement layers (quality layer q >= 1, docs/format.md 15.3): a chunk codes
// each coefficient's layer value directly (no differences in the approximation
// band). A coefficient non-zero in an earlier layer ("significant") is coded in
// a context of its own per track class; the others as layer 0 codes its
// coefficients, with the parent class (of this layer's values) cut to 0..1.

// The coder-0 model of coefficient k of band b (m[class][first][second]):
// layer 0 (earlier null) [prev][parent class]; a refinement layer [0][2] when
// significant, else [prev][min(parent class, 1)]. q: this layer's values of the track.
std::pair<int, int> wavelet_range_model(const WaveletSegment& ws, int b, const std::vector<std::int64_t>& q,
                                        const std::vector<std::int64_t>* earlier, int k, int prev);
// Coder 1's context of the same: layer 0 wavelet_rans_context; a refinement
// layer class x 3 + 2 when significant, else class x 3 + (prev == 0 ? 0 : 1).
int wavelet_chunk_rans_context(const WaveletSegment& ws, int b, int klass, const std::vector<std::int64_t>* earlier,
                               int k, int prev);

// The magnitude class (0..2) of detail coefficient k's parent: the coefficient
// at the same time in the next coarser detail band (none for the coarsest).
int parent_class(const WaveletSegment& ws, int b, const std::vector<std::int64_t>& q, int k);

// The band a chunk holds, or -1.
int band_of_chunk(const WaveletSegment& ws, int level);

// The checksum a chunk stores: of `signals` in order.
std::uint32_t signals_checksum(const std::vector<const std::vector<double>*>& signals);

}  // namespace motion::codecs
