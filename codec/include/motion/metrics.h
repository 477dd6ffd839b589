// Error metrics of the paper (equations 25-28; docs/method.md#measures) and maxima.
//
// Position errors are Euclidean distances between world positions of the same
// node (joints and End Sites) in the same frame, in file length units. The
// angle error is the mean absolute difference of the rotation channel values,
// in degrees, each difference wrapped to [-180, 180].
#pragma once

#include <vector>

#include "motion/export.h"
#include "motion/skeleton.h"
#include "motion/status.h"

MOTION_API_BEGIN
namespace motion {

struct NodeError {
  int node = -1;
  double mean_position_error = 0.0;  // eq. 25: mean over frames
  double max_position_error = 0.0;
  int max_frame = 0;             // frame of the maximum
  double max_shell_error = 0.0;  // at this joint's virtual points (when a shell is given)
};

struct ErrorReport {
  int frames = 0;
  double mean_position_error = 0.0;  // eq. 26: mean over frames and nodes
  double max_position_error = 0.0;
  int max_frame = 0;
  int max_node = -1;
  double mean_angle_error = 0.0;         // eq. 27-28, degrees
  double max_shell_error = 0.0;          // at the virtual points (0 unless a shell distance is given)
  std::vector<NodeError> per_node;       // every node, node order
  std::vector<NodeError> end_effectors;  // the skeleton's end effectors, node order
  // Per frame, over the nodes (joints and End Sites): the largest and the mean position error.
  std::vector<double> frame_max_position_error;
  std::vector<double> frame_mean_position_error;
};

// Compares `decoded` against `original`. With shell > 0, also the virtual
// points of every joint j: p_j + W_j (shell e_k), k = X, Y, Z, which make the
// bound cover rotations that move no joint. Fails with kSkeletonMismatch when
// the skeletons or frame counts differ.
StatusOr<ErrorReport> compare_clips(const Clip& original, const Clip& decoded, double shell = 0.0);

}  // namespace motion
MOTION_API_END
