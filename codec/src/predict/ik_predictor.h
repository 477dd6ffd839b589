// Internal: the minimum-acceleration damped least-squares step of IKBP
// (docs/method.md#damped-least-squares):
//
//   da = v + J^T (J J^T + lambda^2 I)^-1 (dx - J v)
//
// J is m x n (m = 3 x end effectors, n = chain angles), v the last decoded
// change of the angles, dx the decoded change of the end-effector positions.
// Plain loops in a fixed order and a hand-written Cholesky factorisation, so
// the arithmetic is the same on every compiler and build.
#pragma once

#include <vector>

namespace motion::predict {

// `jacobian` row-major m x n. Returns da (n values). With m == 0 returns v.
std::vector<double> damped_least_squares_step(const std::vector<double>& jacobian, int m, int n,
                                              const std::vector<double>& dx, const std::vector<double>& v,
                                              double lambda);

}  // namespace motion::predict
