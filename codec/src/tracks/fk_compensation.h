// Internal: forward-kinematics compensation (paper Fig. 3;
// docs/method.md#fk-compensation), which IKBP's and FKBC's encoders share.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "motion/converted_angles.h"
#include "motion/kinematics.h"

namespace motion::codecs {

// Forward-kinematics compensation (paper Fig. 3): the (theta, phi) that point
// swing-twist joint `spec`'s link from its decoded position `from` at its
// primary child's true position (`world`: the frame's true world transforms),
// phi unwrapped near `prev_phi`; `t` is the child's decoded local translation.
// Only where the child sits along the link (t within 3 degrees of u0): W_j t
// must point at the true child, and W_j u0 differs from W_j t by
// W_j (u0 - t/|t|), taken at the true rotation (exact to first order in that
// small angle). False where it does not apply (then code the true angles).
bool aim_link(const JointAngleSpec& spec, const Eigen::Vector3d& from, const Eigen::Vector3d& t,
              const std::vector<Transform>& world, double prev_phi, double* theta, double* phi);

}  // namespace motion::codecs
