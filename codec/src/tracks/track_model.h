// Internal: the track model of the converted-angle codecs (IKBP and FKBC):
// which values a frame codes (position channels, Euler channels of fallback
// joints, (theta, phi) and psi of swing-twist joints, IKBP's tips) in which
// order, their step exponents and steps, and the angle layout and exponents
// as the parameter blocks hold them (docs/format.md; docs/method.md#converted-angles).
#pragma once

#include <cstdint>
#include <vector>

#include "motion/converted_angles.h"
#include "motion/kinematics.h"
#include "motion/skeleton.h"
#include "motion/status.h"
#include "stream/byte_reader.h"
#include "stream/byte_writer.h"

namespace motion::codecs {

enum TrackKind : int {
  kTrackPosition = 0,  // a position channel (file units)
  kTrackEuler = 1,     // a rotation channel of a fallback joint (degrees)
  kTrackPsi = 2,       // twist of a swing-twist joint (radians)
  kTrackTip = 3,       // one axis of an end effector's tip (file units)
  kTrackChain = 4,     // theta or phi of a chain joint, IK-predicted (radians)
  kTrackFree = 5,      // theta or phi of a joint off every chain (radians)
  kTrackKinds = 6,
};

struct Track {
  int kind = 0;
  int joint = -1;     // layout index (Euler, psi, chain, free)
  int component = 0;  // 0..2 (angle slot, or tip axis)
  int position = -1;  // index among the skeleton's position channels
  int tip = -1;       // index into TrackModel::tips
};

// Everything derived from skeleton + angle layout: the tracks of a frame in
// coding order, chains; for IKBP also its tips and IK variables (empty for FKBC).
struct TrackModel {
  Skeleton skeleton;
  AngleLayout layout;
  PositionRule rule = PositionRule::kAdd;
  std::vector<int> joint_of_node;               // node -> layout index, -1 for End Sites
  std::vector<int> position_channels;           // channel index of each position channel
  std::vector<Track> tracks;                    // coding order within a frame
  std::vector<int> tips;                        // tip node of each IK end effector
  std::vector<int> last_link;                   // layout index of the joint whose direction each tip sets
  std::vector<int> chain_vars;                  // layout indices of the IK variables (2 angles each)
  std::vector<int> var_of_joint;                // layout index -> index into chain_vars, or -1
  std::vector<std::vector<int>> tip_path_vars;  // per tip: chain_vars indices along its path
  std::vector<bool> derived;                    // per layout joint: direction set from a tip
  std::vector<std::vector<int>> chains;         // per node: Skeleton::chain_to
  std::vector<int> last_track;                  // per layout joint: its last track, -1 when it has none
  int position_tracks = 0;                      // the first tracks of a frame: the position channels
  double lambda = 0.0;
  // IKBP revision 2 (codecs/ikbp/ikbp_settings.h): psi of the IK variables is
  // IK-predicted too (3 values per variable), and the history predictions
  // weight the velocity term.
  int revision = 1;
  double velocity_weight = 1.0;
  double tip_velocity_weight = 1.0;
  std::vector<int> subtree_end;  // per node: one past its last descendant (node order is depth first)
  // Per layout joint: whether its converted values are constant over the clip
  // (then predicted, every frame, by fixed_values[3 j + slot], exactly), or empty.
  std::vector<bool> fixed;
  std::vector<double> fixed_values;
};

// The part of the model every converted-angle codec shares: joint_of_node,
// position_channels, chains, no tips, and the position channels' tracks
// (the first tracks of every frame). The codec appends its other tracks,
// then calls finish_tracks.
TrackModel make_track_base(const Skeleton& sk, const AngleLayout& layout, PositionRule rule);
// Sets position_tracks and last_track from the tracks.
void finish_tracks(TrackModel* m);

// Default per-track step exponents (step = unit * 2^(e / 4)). A joint's
// angles get the step of their arm: its primary child's OFFSET, or with
// `links` (clip_link_lengths) the longest the link is over the clip.
std::vector<int> default_track_exponents(const TrackModel& model, double shell,
                                         const std::vector<double>* links = nullptr);

// Per node, the longest distance from its parent over the clip's frames
// (world positions; 0 for roots): its OFFSET's length for a rigid link, but
// where position channels replace the OFFSET (a root's child that carries the
// actor's position) the animated translation, which a rotation of the parent
// swings by its whole length (issue 21: a root at (0, 0, 0) whose child walks
// 1,000 units away).
std::vector<double> clip_link_lengths(const Clip& clip);

// kUnsupported naming the joint when a joint has more than 3 rotation channels
// (the converted-angle codecs, `codec` "IKBP" or "FKBC", code at most 3).
Status check_rotation_channels(const Skeleton& sk, const char* codec);

// The node whose subtree shows each track's error first (StepPlan::owners).
std::vector<int> track_owners(const TrackModel& model);

// The step of each track from the base step and exponents (radians for angles).
std::vector<double> track_steps(const TrackModel& model, double base_step, const std::vector<int>& exponents);

// The angle layout (per joint: kind, primary child + 1, pole) and per-track
// step exponents (count, then one signed byte each), as the IKBP and FKBC
// parameter blocks hold them.
void write_angle_layout(stream::ByteWriter& w, const AngleLayout& layout);
Status read_angle_layout(const Skeleton& sk, stream::ByteReader& r, AngleLayout* layout);
void write_exponents(stream::ByteWriter& w, const std::vector<int>& exponents);
Status read_exponents(stream::ByteReader& r, std::vector<int>* exponents);

}  // namespace motion::codecs
