// Forward kinematics under BVH conventions (docs/method.md#motion-model).
//
// A node's local transform is T(offset (+|replaced by) position channels) * R,
// R the product of its rotation channels in the order listed (column vectors,
// degrees): "Zrotation Xrotation Yrotation" gives R = Rz * Rx * Ry.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "motion/export.h"
#include "motion/skeleton.h"
#include "motion/status.h"

MOTION_API_BEGIN
namespace motion {

struct Transform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

// Rotation by `degrees` about axis 0, 1 or 2 (X, Y, Z).
Eigen::Matrix3d axis_rotation(int axis, double degrees);

// The node's local rotation from one frame row (identity for End Sites).
Eigen::Matrix3d local_rotation(const Node& node, const double* row);
// The node's local translation from one frame row under `rule`.
Eigen::Vector3d local_translation(const Node& node, const double* row, PositionRule rule);

// World transforms of every node for one frame row; `out` is resized to node_count().
void world_transforms(const Skeleton& sk, const double* row, PositionRule rule, std::vector<Transform>* out);

// World positions of every node (joints and End Sites) in frame `frame`.
std::vector<Eigen::Vector3d> world_positions(const Clip& clip, int frame);

// World positions for frames [from, to] inclusive, frame-major: element
// (f - from) * node_count() + node. Fails with kInvalidArgument when the range
// is empty or outside the clip.
StatusOr<std::vector<Eigen::Vector3d>> world_positions(const Clip& clip, int from, int to);

// Extent along Y of all joint and End Site positions in frame 0.
double skeleton_height(const Clip& clip);

}  // namespace motion
MOTION_API_END
