// Internal: IKBP's model (paper section 5; docs/method.md#ikbp): the tips of
// the end effectors, the IK variables of their chains, and the tracks of a
// frame in coding order: position channels, Euler channels of fallback
// joints, the tips (an axis each), then per swing-twist joint in node order
// (theta, phi) unless its direction is set from a tip, then psi.
//
// Parameter block (lossy): the angle layout and the per-track step exponents
// (tracks/track_model.h).
#pragma once

#include <vector>

#include "motion/status.h"
#include "stream/stream_header.h"
#include "tracks/track_model.h"

namespace motion::codecs {

// Default IKBP damping when none is given: this fraction of the skeleton height.
inline constexpr double kDefaultLambdaFraction = 1.0;

// The most end effectors (tips) an IKBP model may have: the damped
// least-squares step of a frame costs about (3 T)^2 x (chain angles) + (3 T)^3 / 6
// operations, so a frame's IK work per coded value stays below (3 T)^2 / 2 = 4608
// (docs/reliability.md, "Resource bounds"). Real skeletons have 5 to about 30.
inline constexpr std::size_t kMaxIkbpTips = 32;

// kLimit "IKBP: N end effectors, more than 32 ..." when the model has too many tips.
Status check_ikbp_tips(const TrackModel& model);

// Builds the model. Deterministic: encoder and decoder call it with the same inputs.
TrackModel make_ikbp_model(const Skeleton& sk, const AngleLayout& layout, PositionRule rule, double lambda);

// The parameter block: angle layout (per joint: kind, primary child + 1, pole) and exponents.
std::vector<std::uint8_t> write_ikbp_params(const TrackModel& model, const std::vector<int>& exponents);
Status read_ikbp_params(const stream::StreamHeader& header, AngleLayout* layout, std::vector<int>* exponents);

}  // namespace motion::codecs
