// Internal: hierarchical step sizes. A value whose error moves points at
// distance `arm` gets the step base * ref / arm (clamped to 1/16 .. 16 times),
// stored as an exponent e with step = base * 2^(e / 4).
#pragma once

#include <vector>

#include "motion/skeleton.h"

namespace motion::codecs {

// Longest path (sum of link lengths) from each node to any node below it.
std::vector<double> node_reaches(const Skeleton& sk);

// Half the longest reach from a root: the arm at which a step is the base step.
double reference_arm(const Skeleton& sk, const std::vector<double>& reaches);

// round(4 log2(clamp(ref / arm, 1/16, 16))).
int step_exponent(double ref, double arm);

}  // namespace motion::codecs
