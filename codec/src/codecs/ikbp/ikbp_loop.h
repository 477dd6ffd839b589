// Internal: IKBP's closed loop (paper section 5; docs/method.md#ikbp), the
// part its encoder and decoder share.
//
// Per frame, from the decoded previous frames, in this order:
//   1. position channels and the Euler values of fallback joints: constant
//      velocity (2 x1 - x2) prediction;
//   2. the tips of the end effectors (the End Site, or the joint itself when
//      its End Site is at 0 0 0): constant-velocity prediction (the paper
//      uses the last frame; constant velocity spent 30 % fewer tip bits on a
//      Bandai walk), a finer step;
//   3. per swing-twist joint, parents first: (theta, phi) of chain joints by
//      the damped least-squares IK step from the decoded tips and the last
//      decoded change of the angles (predict/ik_predictor.h), of joints off
//      every chain by constant velocity; the last link of each chain is not
//      coded but points from its joint's decoded position to the decoded tip;
//      then psi, last-frame prediction, coded against the decoded direction and
//      parent (so a swing near 180 degrees, where the swing's own twist is
//      ill-conditioned, still rebuilds the rotation).
// Each coded value's residual is round((actual - predicted) / step). The tips'
// residuals go to a range-coder stream of their own (contexts from tips only),
// so end-effector trajectories decode without the rest: run_ikbp_tips codes
// them, for the whole segment, ahead of the other tracks (the loop reads the
// decoded tips), and a trajectory read runs it alone. The loop below is run
// by both sides, the encoder's ResidualIO choosing residuals and
// the decoder's reading them, so both compute the same values bit for bit.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "entropy/residual_model.h"
#include "motion/converted_angles.h"
#include "motion/status.h"
#include "tracks/decoded_place.h"
#include "tracks/track_model.h"

namespace motion::codecs {

struct TrackContexts {
  entropy::ResidualModel value[kTrackKinds][entropy::kResidualBuckets][entropy::kResidualBuckets];
};

// Chooses the residual of one track value; the encoder quantises and codes
// it, the decoder reads it.
class ResidualIO {
 public:
  virtual ~ResidualIO() = default;
  virtual std::int64_t residual(int frame, int track, double predicted, double step, entropy::ResidualModel& model) = 0;
  // Called before the (theta, phi) of swing-twist joint `joint` (layout index)
  // are coded in `frame`, with what is decoded so far: the encoder's chance to
  // aim the link at the child's true position from the joint's decoded one
  // (forward-kinematics compensation). The decoder ignores it.
  virtual void begin_joint(int /*frame*/, int /*joint*/, const ConvertedClip& /*decoded*/) {}
  // The loop's place cache (valid while it runs), for the encoder's decoded_place calls.
  PlaceCache* places = nullptr;
};

// Runs the closed loop over one segment of `frames` frames: the tips
// (run_ikbp_tips), then every other track frame by frame; fills `decoded`
// (converted angles and position channels).
Status run_ikbp_segment(const TrackModel& model, const std::vector<double>& steps, int frames, ResidualIO& io,
                        ConvertedClip* decoded);

// Constant-velocity extrapolation, shared by the loop and the tip-only decoder.
inline double velocity_prediction(double x1, double x2) { return 2.0 * x1 - x2; }

// Checksum of a segment's decoded converted values, stored at the start of each chunk.
std::uint32_t converted_checksum(const ConvertedClip& c);

// The tips of one segment ([frame][tip]) from their own residuals alone (io
// is asked for the tip tracks only): constant-velocity prediction, contexts
// from the tips only. What run_ikbp_segment decodes, and all a trajectory of
// a tip reads.
std::vector<std::vector<Eigen::Vector3d>> run_ikbp_tips(const TrackModel& m, const std::vector<double>& steps,
                                                        int frames, ResidualIO& io);

}  // namespace motion::codecs
