// Internal: FKBC, wavelet coding with forward-kinematics compensation (paper
// section 4; METHOD.md section 3), and DWT, the paper's wavelet baseline (the
// same transform straight on the Euler channels, one step for all). Both use
// the progressive chunk structure of progressive.h.
//
// FKBC tracks, in coding order: the position channels, then per joint in node
// order (parents first) its Euler channels (fallback joints) or its theta and
// phi, then psi. With FK compensation, each joint's (theta, phi) signal aims
// its link from its decoded position (all ancestors already coded and decoded
// over the segment) at its primary child's true position (aim_link), and psi
// is the closed-loop twist against the decoded parent and direction. Angle
// signals are unwrapped over time before the transform.
//
// FKBC parameter block: the geometry (progressive.h), the angle layout and per-track step exponents
// (ikbp_shared.h), a flags byte (bit 0: FK compensation was used; the decoder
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

#include <functional>
#include <memory>

#include "codecs/ikbp_shared.h"
#include "codecs/progressive.h"
#include "codecs/spblf.h"
#include "motion/codec.h"

namespace motion::codecs {

struct RoiSpec {
  std::vector<int> nodes;
  std::vector<std::pair<int, int>> frames;
  int shift = 0;
};

// The FKBC track model: an IkbpModel whose tracks are FKBC's (position,
// Euler, kTrackFree for theta and phi, psi).
IkbpModel make_fkbc_model(const Skeleton& sk, const AngleLayout& layout, PositionRule rule);

StepPlan fkbc_step_plan(const Clip& clip, double shell);
StepPlan dwt_step_plan(const Clip& clip);

std::vector<std::uint8_t> write_fkbc_params(const Geometry& g, const IkbpModel& m, const std::vector<int>& exponents,
                                            const RoiSpec& roi, bool fk_compensation);
// The wavelet tracks of an FKBC model with these steps (radians for angles) and ROI.
ProgressiveSetup fkbc_setup(const IkbpModel& m, const std::vector<double>& steps, const RoiSpec& roi);

// `roi` nodes must be valid node indices and frames within the clip.
StatusOr<EncodedStream> encode_fkbc(const Clip& clip, stream::StreamHeader header, const RoiSpec& roi,
                                    bool fk_compensation, const std::vector<int>* exponents = nullptr);
StatusOr<EncodedStream> encode_dwt(const Clip& clip, stream::StreamHeader header, const std::vector<int>* exponents = nullptr);

// What a decoder needs of a lossy FKBC or DWT stream: the tracks and how
// their signals become channel rows.
struct ProgressiveCodec {
  ProgressiveSetup setup;
  // signals: one per track at some level, `frames` samples each -> frames x channels rows.
  std::function<Status(const std::vector<std::vector<double>>& signals, int frames, double* rows)> to_rows;
};
StatusOr<ProgressiveCodec> fkbc_codec(const stream::StreamHeader& header);
StatusOr<ProgressiveCodec> dwt_codec(const stream::StreamHeader& header);

// Whether a stream uses the progressive structure (lossy FKBC or DWT).
inline bool is_progressive(const stream::StreamHeader& h) {
  return (h.codec == CodecId::kFkbc || h.codec == CodecId::kDwt) && h.mode != CodingMode::kLossless;
}

}  // namespace motion::codecs
