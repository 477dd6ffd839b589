// The skeleton and the clip: what a BVH file holds, in memory.
//
// A Skeleton is a flat list of nodes in file order (parents before children).
// A node is a JOINT/ROOT or an End Site. End Sites are nodes with no channels,
// flagged `is_end_site`, named "<parent>_end". Several ROOT hierarchies are
// supported: each root has parent -1.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "motion/export.h"
#include "motion/wire_ids.h"

MOTION_API_BEGIN
namespace motion {

// "Xposition", ...
const char* channel_name(Channel c);
inline bool is_position(Channel c) { return static_cast<int>(c) < 3; }
inline bool is_rotation(Channel c) { return static_cast<int>(c) >= 3; }
// 0, 1, 2 for X, Y, Z.
inline int channel_axis(Channel c) { return static_cast<int>(c) % 3; }

const char* position_rule_name(PositionRule r);  // "replace" / "add"

struct Node {
  std::string name;
  int parent = -1;  // index into Skeleton::nodes, -1 for a root
  bool is_end_site = false;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<Channel> channels;  // in file order; empty for End Sites
  int first_channel = 0;          // index of channels[0] in a frame row
  std::vector<int> children;      // node indices, file order
};

class Skeleton {
 public:
  std::vector<Node> nodes;

  int node_count() const { return static_cast<int>(nodes.size()); }
  // Number of JOINT/ROOT nodes (End Sites excluded).
  int joint_count() const;
  // Total channels per frame (cached by finalize()).
  int channel_count() const { return channel_count_; }
  // Index of the node with this name, or -1.
  int find(const std::string& name) const;
  // Indices of the roots.
  std::vector<int> roots() const;
  // End effectors: joints all of whose children are End Sites, or that have none.
  std::vector<int> end_effectors() const;
  // Node indices from a root down to `node`, root first.
  std::vector<int> chain_to(int node) const;
  // Length of the link from node's parent to node: |offset|.
  double link_length(int node) const { return nodes[static_cast<std::size_t>(node)].offset.norm(); }

  // Recomputes children, first_channel and the channel count from parent/channels.
  // Call after changing nodes.
  void finalize();
  // Same names, parents, offsets (bit exact) and channels.
  bool same_as(const Skeleton& other) const;

 private:
  int channel_count_ = 0;
};

// A motion clip: skeleton, frame time and channel values.
struct Clip {
  Skeleton skeleton;
  double frame_time = 0.0;  // seconds
  int frames = 0;
  // frames x skeleton.channel_count() values, row-major, as parsed (degrees, file units).
  std::vector<double> values;
  PositionRule position_rule = PositionRule::kAdd;

  int channel_count() const { return skeleton.channel_count(); }
  const double* frame(int f) const {
    return values.data() + static_cast<std::size_t>(f) * static_cast<std::size_t>(channel_count());
  }
  double* frame(int f) {
    return values.data() + static_cast<std::size_t>(f) * static_cast<std::size_t>(channel_count());
  }
};

}  // namespace motion
MOTION_API_END
