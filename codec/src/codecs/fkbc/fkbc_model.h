// Internal: FKBC, wavelet coding with forward-kinematics compensation (paper
// section 4; docs/method.md#fkbc), and DWT, the paper's wavelet baseline (the
// same transform straight on the Euler channels, one step for all). Both use
// the progressive chunk structure of progressive/progressive_layout.h.
//
// FKBC tracks, in coding order: the position channels, then per joint in node
// order (parents first) its Euler channels (fallback joints) or its theta and
// phi, then psi. With FK compensation, each joint's (theta, phi) signal aims
// its link from its decoded position (all ancestors already coded and decoded
// over the segment) at its primary child's true position (aim_link), and psi
// is the closed-loop twist against the decoded parent and direction. Angle
// signals are unwrapped over time before the transform.
//
// FKBC parameter block: the geometry (progressive/progressive_layout.h), the angle layout and per-track step exponents
// (tracks/track_model.h), a flags byte (bit 0: FK compensation was used; the decoder
// does not need it), the ROI shift, the ROI nodes (varint count, varint node
// indices) and the ROI frame ranges (varint count, varint first and last frame
// of each). ROI tracks: those of the joints and position channels on the path
// from the root to each ROI node (the node's own rotation excluded: it moves
// only what lies below).
//
// DWT parameter block: the geometry, varint channel count, one signed exponent byte per channel.
//
// Lossless FKBC and DWT streams are coded as SPBLF lossless under their own
// codec id, with no levels.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "progressive/progressive_layout.h"
#include "tracks/track_model.h"

namespace motion::codecs {

struct RoiSpec {
  std::vector<int> nodes;
  std::vector<std::pair<int, int>> frames;
  int shift = 0;
};

// The FKBC track model: an TrackModel whose tracks are FKBC's (position,
// Euler, kTrackFree for theta and phi, psi).
TrackModel make_fkbc_model(const Skeleton& sk, const AngleLayout& layout, PositionRule rule);

// The FKBC track model: the position channels' tracks, then per joint in
// node order its Euler channels or kTrackFree theta and phi, then psi.
TrackModel make_fkbc_model(const Skeleton& sk, const AngleLayout& layout, PositionRule rule);

std::vector<std::uint8_t> write_fkbc_params(const Geometry& g, const TrackModel& m, const std::vector<int>& exponents,
                                            const RoiSpec& roi, bool fk_compensation);
// The wavelet tracks of an FKBC model with these steps (radians for angles) and ROI.
ProgressiveSetup fkbc_setup(const TrackModel& m, const std::vector<double>& steps, const RoiSpec& roi);

// Reads an FKBC parameter block: the geometry, model, steps and ROI of the stream.
struct FkbcParams {
  Geometry geometry;
  TrackModel model;
  std::vector<int> exponents;
  RoiSpec roi;
};
StatusOr<FkbcParams> read_fkbc_params(const stream::StreamHeader& h);

}  // namespace motion::codecs
