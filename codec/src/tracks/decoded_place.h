// Internal: where a node is in a frame by the values decoded so far (its
// ancestors' decoded converted angles and position channels): what the IKBP
// loop and the encoders' forward-kinematics compensation aim from.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "motion/converted_angles.h"
#include "tracks/track_model.h"

namespace motion::codecs {

// The world places of frame `frame`'s nodes whose values are final: every
// position channel and every track of the node's joint decoded (and so never
// written again in that frame). decoded_place starts its walk down from the
// deepest such ancestor instead of the root; what it stores are the doubles of
// the walk itself (the same operations in the same order), so the results do
// not depend on what is cached. Filled by the IKBP loop (codecs/ikbp/ikbp_loop.h) as it decodes.
struct PlaceCache {
  int frame = -1;                         // the frame the entries are of; -1: none yet
  std::vector<double> row;                // frame's position channels in a frame row
  std::vector<char> final_joint;          // per layout joint
  std::vector<char> known;                // per node: position and rotation hold
  std::vector<Eigen::Vector3d> position;  // p_n
  std::vector<Eigen::Matrix3d> rotation;  // W_n (after the node's own rotation)
};

// Where `node` is in frame f by its ancestors' frame-f decoded values
// (meaningful once they are all decoded: joints are coded parents first).
struct DecodedPlace {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d parent_rotation = Eigen::Matrix3d::Identity();
};
// With `cache` (the loop's, for frame f) the walk starts at the deepest known ancestor.
DecodedPlace decoded_place(const TrackModel& m, const ConvertedClip& decoded, int f, int node,
                           PlaceCache* cache = nullptr);

// The local translation of `node` in frame f (OFFSET and decoded position channels).
Eigen::Vector3d decoded_translation(const TrackModel& m, const ConvertedClip& decoded, int f, int node);

// Frame f's position channels are all decoded: entries of frame f may be kept from now on.
void begin_places(const TrackModel& m, const ConvertedClip& decoded, int f, PlaceCache* cache);

}  // namespace motion::codecs
