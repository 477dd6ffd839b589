// Internal: IKBP, inverse-kinematics-based prediction (paper section 5;
// METHOD.md section 4), the part its encoder and decoder share.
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
// so end-effector trajectories decode without the rest. The loop below is run
// by both sides, the encoder's ResidualIO choosing residuals and
// the decoder's reading them, so both compute the same values bit for bit.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "entropy/range_decoder.h"
#include "entropy/residual_model.h"
#include "motion/converted_angles.h"
#include "motion/kinematics.h"
#include "motion/skeleton.h"
#include "motion/status.h"
#include "stream/byte_reader.h"
#include "stream/byte_writer.h"
#include "stream/stream_header.h"

namespace motion::codecs {

enum IkbpTrackKind : int {
  kTrackPosition = 0,  // a position channel (file units)
  kTrackEuler = 1,     // a rotation channel of a fallback joint (degrees)
  kTrackPsi = 2,       // twist of a swing-twist joint (radians)
  kTrackTip = 3,       // one axis of an end effector's tip (file units)
  kTrackChain = 4,     // theta or phi of a chain joint, IK-predicted (radians)
  kTrackFree = 5,      // theta or phi of a joint off every chain (radians)
  kTrackKinds = 6,
};

struct IkbpTrack {
  int kind = 0;
  int joint = -1;      // layout index (Euler, psi, chain, free)
  int component = 0;   // 0..2 (angle slot, or tip axis)
  int position = -1;   // index among the skeleton's position channels
  int tip = -1;        // index into IkbpModel::tips
};

// Everything derived from skeleton + angle layout: tracks, chains, tips.
struct IkbpModel {
  Skeleton skeleton;
  AngleLayout layout;
  PositionRule rule = PositionRule::kAdd;
  std::vector<int> joint_of_node;       // node -> layout index, -1 for End Sites
  std::vector<int> position_channels;   // channel index of each position channel
  std::vector<IkbpTrack> tracks;        // coding order within a frame
  std::vector<int> tips;                // tip node of each IK end effector
  std::vector<int> last_link;           // layout index of the joint whose direction each tip sets
  std::vector<int> chain_vars;          // layout indices of the IK variables (2 angles each)
  std::vector<int> var_of_joint;        // layout index -> index into chain_vars, or -1
  std::vector<std::vector<int>> tip_path_vars;  // per tip: chain_vars indices along its path
  std::vector<bool> derived;            // per layout joint: direction set from a tip
  std::vector<std::vector<int>> chains;  // per node: Skeleton::chain_to
  std::vector<int> last_track;          // per layout joint: its last track, -1 when it has none
  int position_tracks = 0;              // the first tracks of a frame: the position channels
  double lambda = 0.0;
};

// The world places of frame `frame`'s nodes whose values are final: every
// position channel and every track of the node's joint decoded (and so never
// written again in that frame). decoded_place starts its walk down from the
// deepest such ancestor instead of the root; what it stores are the doubles of
// the walk itself (the same operations in the same order), so the results do
// not depend on what is cached. Filled by run_ikbp_segment as it decodes.
struct PlaceCache {
  int frame = -1;                        // the frame the entries are of; -1: none yet
  std::vector<double> row;               // frame's position channels in a frame row
  std::vector<char> final_joint;         // per layout joint
  std::vector<char> known;               // per node: position and rotation hold
  std::vector<Eigen::Vector3d> position;  // p_n
  std::vector<Eigen::Matrix3d> rotation;  // W_n (after the node's own rotation)
};

// Builds the model. Deterministic: encoder and decoder call it with the same inputs.
IkbpModel make_ikbp_model(const Skeleton& sk, const AngleLayout& layout, PositionRule rule, double lambda);

// Default per-track step exponents (step = unit * 2^(e / 4)).
std::vector<int> ikbp_default_exponents(const IkbpModel& model, double shell);

// kUnsupported naming the joint when a joint has more than 3 rotation channels
// (the converted-angle codecs, `codec` "IKBP" or "FKBC", code at most 3).
Status check_rotation_channels(const Skeleton& sk, const char* codec);

// The node whose subtree shows each track's error first (StepPlan::owners).
std::vector<int> track_owners(const IkbpModel& model);

// The step of each track from the base step and exponents (radians for angles).
std::vector<double> ikbp_steps(const IkbpModel& model, double base_step, const std::vector<int>& exponents);

// The angle layout (per joint: kind, primary child + 1, pole) and per-track
// step exponents (count, then one signed byte each), as the IKBP and FKBC
// parameter blocks hold them.
void write_angle_layout(stream::ByteWriter& w, const AngleLayout& layout);
Status read_angle_layout(const Skeleton& sk, stream::ByteReader& r, AngleLayout* layout);
void write_exponents(stream::ByteWriter& w, const std::vector<int>& exponents);
Status read_exponents(stream::ByteReader& r, std::vector<int>* exponents);

// Parameter block: angle layout (per joint: kind, primary child + 1, pole) and exponents.
std::vector<std::uint8_t> write_ikbp_params(const IkbpModel& model, const std::vector<int>& exponents);
Status read_ikbp_params(const stream::StreamHeader& header, AngleLayout* layout,
                        std::vector<int>* exponents);

struct IkbpModels {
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

// Where `node` is in frame f by its ancestors' frame-f decoded values
// (meaningful once they are all decoded: joints are coded parents first).
struct DecodedPlace {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d parent_rotation = Eigen::Matrix3d::Identity();
};
// With `cache` (run_ikbp_segment's, for frame f) the walk starts at the deepest known ancestor.
DecodedPlace decoded_place(const IkbpModel& m, const ConvertedClip& decoded, int f, int node,
                           PlaceCache* cache = nullptr);

// The local translation of `node` in frame f (OFFSET and decoded position channels).
Eigen::Vector3d decoded_translation(const IkbpModel& m, const ConvertedClip& decoded, int f, int node);

// Forward-kinematics compensation (paper Fig. 3): the (theta, phi) that point
// swing-twist joint `spec`'s link from its decoded position `from` at its
// primary child's true position (`world`: the frame's true world transforms),
// phi unwrapped near `prev_phi`; `t` is the child's decoded local translation.
// Only where the child sits along the link (t within 3 degrees of u0): W_j t
// must point at the true child, and W_j u0 differs from W_j t by
// W_j (u0 - t/|t|), taken at the true rotation (exact to first order in that
// small angle). False where it does not apply (then code the true angles).
bool aim_link(const JointAngleSpec& spec, const Eigen::Vector3d& from, const Eigen::Vector3d& t,
              const std::vector<Transform>& world, double prev_phi, double* theta, double* phi);

// Runs the closed loop over one segment of `frames` frames; fills
// `decoded` (converted angles and position channels) and the decoded tips.
Status run_ikbp_segment(const IkbpModel& model, const std::vector<double>& steps, int frames, ResidualIO& io,
                        ConvertedClip* decoded);

// Constant-velocity extrapolation, shared by the loop and the tip-only decoder.
inline double velocity_prediction(double x1, double x2) { return 2.0 * x1 - x2; }

// The tips of one segment from its tip stream alone (the chunk's first range
// coder stream): what trajectories of end effectors read without decoding the
// other joints. The values equal those the full loop decodes.
std::vector<std::vector<Eigen::Vector3d>> decode_ikbp_tip_stream(const IkbpModel& m, const std::vector<double>& steps,
                                                                  int frames, entropy::RangeDecoder& rc);

// Checksum of a segment's decoded converted values, stored at the start of each chunk.
std::uint32_t converted_checksum(const ConvertedClip& c);


}  // namespace motion::codecs
