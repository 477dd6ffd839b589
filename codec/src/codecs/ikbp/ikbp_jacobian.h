// Internal: forward kinematics of one frame of IKBP's converted values, and
// revision 2's Jacobian of the tips through it (ikbp_model_v2.h).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "tracks/track_model.h"

namespace motion::codecs {

struct FramePose {
  std::vector<Eigen::Matrix3d> rotation;  // world, per node
  std::vector<Eigen::Vector3d> position;  // world, per node
};

// Poses nodes [first, end) (their parents before `first` posed already) from
// `row` (a frame of channel values: its position channels are read) and
// `angles` (layout joints x 3 converted values).
void pose_nodes(const TrackModel& m, const double* row, const double* angles, int first, int end, FramePose* pose);

// Revision 2: d(tip position) / d(angle) of every IK variable's theta, phi and
// psi at `angles`, by forward differences through pose_nodes (each joint's
// true lever: the decoded translations, the off-axis children), row-major
// (3 x tips) x (3 x variables); `pose` is the frame posed at `angles`.
std::vector<double> tip_jacobian(const TrackModel& m, const double* row, std::vector<double>& angles,
                                 const FramePose& pose);

}  // namespace motion::codecs
