// Internal: IKBP's model revision 2 (docs/method.md#ikbp-revision-2), carried
// in format version-2 streams; version-1 streams keep ikbp_model.h's.
//
// What changes against revision 1:
//  - tips: the paper's chain ends, one per limb and the head. A joint that
//    branches into sub-chains that do not branch again (CMU's hand: fingers and
//    thumb) ends its chains itself; the End Sites below it are derived.
//  - IK variables: the swing-twist joints on a tip's path, theta, phi and psi,
//    with the Jacobian of the frame's forward kinematics (ikbp_jacobian.h): each
//    joint's true lever, from the decoded translations where position channels
//    replace the OFFSET, and the joints whose off-axis children carry the chain
//    (Bandai's Hips and Chest); except the joints whose converted values never
//    change over the clip (Bandai's joint_Root): the block holds their values,
//    which predict them exactly in every frame.
//  - history prediction x1 + w (x1 - x2), w written in the block (tracks and tips apart).
//
// Parameter block: u8 revision (2), f64 velocity weight, f64 tip velocity
// weight, varint joint count then one u8 per layout joint (1: fixed, no IK
// variable), then per fixed joint (in joint order) its 3 converted values
// (f64), then revision 1's block (angle layout, step exponents).
#pragma once

#include <vector>

#include "codecs/ikbp/ikbp_settings.h"
#include "motion/converted_angles.h"
#include "motion/status.h"
#include "stream/stream_header.h"
#include "tracks/track_model.h"

namespace motion::codecs {

struct IkbpParams {
  AngleLayout layout;
  std::vector<int> exponents;
  IkbpSettings settings;       // revision 1: its defaults
  std::vector<bool> fixed;     // revision 2, per layout joint: constant, no IK variable
  std::vector<double> values;  // revision 2: the 3 converted values of each fixed joint, in joint order
};

// Per layout joint: whether its converted values are the same in every frame;
// sets p->fixed and p->values.
void find_fixed_joints(const ConvertedClip& c, IkbpParams* p);

TrackModel make_ikbp_model_v2(const Skeleton& sk, const IkbpParams& p, PositionRule rule, double lambda);

// Revision 2's default step exponents: default_track_exponents, with the lever
// of each joint's angles taken from the clip's translations of its children
// where position channels give them (a joint above the moving hips moves them
// by its angle times their distance from it, not times the OFFSET).
std::vector<int> ikbp_v2_exponents(const TrackModel& m, const Clip& clip, double shell);

std::vector<std::uint8_t> write_ikbp_params_v2(const IkbpParams& p);
// Reads either revision's block, by the stream's version.
Status read_ikbp_params_any(const stream::StreamHeader& h, IkbpParams* p);

// The model of a lossy IKBP stream, by its version.
TrackModel ikbp_model_for(const stream::StreamHeader& h, const IkbpParams& p);

}  // namespace motion::codecs
