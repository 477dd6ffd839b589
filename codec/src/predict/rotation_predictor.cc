#include "predict/rotation_predictor.h"

#include <cmath>

#include "motion/converted_angles.h"
#include "motion/kinematics.h"

namespace motion::codecs {
namespace {

Eigen::Vector3d unit(int axis) { return Eigen::Vector3d::Unit(axis); }

// The angle (degrees) of the rotation about `axis` that takes `from` closest to `to`.
double angle_about(int axis, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d a = unit(axis);
  const Eigen::Vector3d f = from - a * a.dot(from);
  const Eigen::Vector3d t = to - a * a.dot(to);
  return std::atan2(a.dot(f.cross(t)), f.dot(t)) * (180.0 / 3.14159265358979323846);
}

double unwrap_near(double v, double near) { return v + 360.0 * std::round((near - v) / 360.0); }

}  // namespace

Eigen::Matrix3d RotationPredictor::matrix(const RotationTriple& t, const double* e) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (int k = 0; k < 3; ++k) r = r * axis_rotation(t.axes[k], e[k]);
  return r;
}

RotationPredictor::RotationPredictor(const RotationTriple& t, const double* e1, const double* e2)
    : RotationPredictor(t, matrix(t, e1), matrix(t, e2), e1, e2) {}

RotationPredictor::RotationPredictor(const RotationTriple& t, const Eigen::Matrix3d& r1, const Eigen::Matrix3d& r2,
                                     const double* e1, const double* e2)
    : triple_(t) {
  for (int k = 0; k < 3; ++k) near_[k] = 2.0 * e1[k] - e2[k];
  target_ = r1 * r2.transpose() * r1;
}

double RotationPredictor::predict(int k, const double* decoded) const {
  const int* axes = triple_.axes;
  if (k == 0) return euler_from_matrix(target_, axes, near_)[0];
  // M = R0(a0)^T R^ = R1(a1) R2(a2): axis 2 is fixed by R2, so R1 takes e2 to M e2.
  const Eigen::Matrix3d m = axis_rotation(axes[0], decoded[0]).transpose() * target_;
  if (k == 1) return unwrap_near(angle_about(axes[1], unit(axes[2]), m * unit(axes[2])), near_[1]);
  // N = R1(a1)^T M = R2(a2): R2 takes the next axis to N times it.
  const Eigen::Matrix3d n = axis_rotation(axes[1], decoded[1]).transpose() * m;
  const int other = (axes[2] + 1) % 3;
  return unwrap_near(angle_about(axes[2], unit(other), n * unit(other)), near_[2]);
}

}  // namespace motion::codecs
