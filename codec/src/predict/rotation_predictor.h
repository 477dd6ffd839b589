// Internal: rotation-space prediction of a joint's three Euler angles, the
// lossless channel coder's predictor of order kRotationOrder
// (channels/channel_model.h; docs/format.md, the channel coder).
#pragma once

#include <Eigen/Core>

namespace motion::codecs {

// A joint's three rotation channels on three distinct axes, in channel order.
struct RotationTriple {
  int channel[3] = {0, 0, 0};
  int axes[3] = {0, 0, 0};
};

// Rotation-space prediction of a joint's Euler angles (degrees) at frame t
// from frames t-1 (`e1`) and t-2 (`e2`): constant angular velocity,
// R^ = R1 R2^T R1. The angles are predicted in channel order, each given the
// ones already decoded: a0 from R^; a1 as the angle about axis 1 that best
// matches R^ once a0 is known; a2 likewise given a0 and a1. Near gimbal lock,
// where the first and third angles trade off, this conditioning is what
// makes the prediction good. Each angle is unwrapped near 2 e1 - e2.
class RotationPredictor {
 public:
  RotationPredictor(const RotationTriple& t, const double* e1, const double* e2);
  // The same from R1 = matrix(t, e1) and R2 = matrix(t, e2), computed before
  // (a decoder reuses frame t-1's R1 as frame t's R2).
  RotationPredictor(const RotationTriple& t, const Eigen::Matrix3d& r1, const Eigen::Matrix3d& r2, const double* e1,
                    const double* e2);
  // The rotation matrix of the triple's angles `e` (degrees).
  static Eigen::Matrix3d matrix(const RotationTriple& t, const double* e);
  // Prediction of angle k (0, 1, 2) given decoded[0..k-1].
  double predict(int k, const double* decoded) const;

 private:
  const RotationTriple& triple_;
  Eigen::Matrix3d target_;
  double near_[3];
};

}  // namespace motion::codecs
