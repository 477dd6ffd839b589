// Euler angles from a rotation matrix, for the six Tait-Bryan orders.
#include <cmath>
#include <numbers>

#include "motion/converted_angles.h"

namespace motion {
namespace {

constexpr double kToDegrees = 180.0 / std::numbers::pi;
constexpr double kToRadians = std::numbers::pi / 180.0;
// Below this |cos(middle angle)| the first angle is free (gimbal lock).
constexpr double kGimbalLock = 1e-14;

// x plus the multiple of 360 that brings it nearest `near`.
double wrap_near(double x, double near) { return x + 360.0 * std::round((near - x) / 360.0); }

Eigen::Vector3d wrapped_near(const Eigen::Vector3d& a, const double* near) {
  return {wrap_near(a[0], near[0]), wrap_near(a[1], near[1]), wrap_near(a[2], near[2])};
}

double squared_distance(const Eigen::Vector3d& a, const double* near) {
  const Eigen::Vector3d d(a[0] - near[0], a[1] - near[1], a[2] - near[2]);
  return d.squaredNorm();
}

}  // namespace

Eigen::Vector3d euler_from_matrix(const Eigen::Matrix3d& r, const int axes[3], const double* near) {
  const int i = axes[0];
  const int j = axes[1];
  const int k = axes[2];
  // +1 for the cyclic orders (XYZ, YZX, ZXY), -1 for the others.
  const double s = j == (i + 1) % 3 ? 1.0 : -1.0;
  // Row i of R is (cos b cos c, -s cos b sin c, s sin b) in columns (i, j, k).
  const double cb = std::hypot(r(i, i), r(i, j));
  const double b = std::atan2(s * r(i, k), cb);
  double a = 0.0;
  if (cb >= kGimbalLock) {
    a = std::atan2(-s * r(j, k), r(k, k));
  } else if (near != nullptr) {
    a = near[0] * kToRadians;
  }
  // Row j of Ri(a)^T R is row j of Rk(c): sin c = s * m(j, i), cos c = m(j, j).
  const double ca = std::cos(a);
  const double sa = std::sin(a);
  const double c = std::atan2(s * ca * r(j, i) + sa * r(k, i), ca * r(j, j) + s * sa * r(k, j));
  Eigen::Vector3d first(a * kToDegrees, b * kToDegrees, c * kToDegrees);
  if (near == nullptr) return first;
  // The other family: (a + 180, 180 - b, c + 180).
  const Eigen::Vector3d second =
      wrapped_near(Eigen::Vector3d(first[0] + 180.0, 180.0 - first[1], first[2] + 180.0), near);
  first = wrapped_near(first, near);
  return squared_distance(second, near) < squared_distance(first, near) ? second : first;
}

}  // namespace motion
