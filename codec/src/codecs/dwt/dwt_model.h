// Internal: DWT, the paper's wavelet baseline: the 9/7 transform straight on each
// channel (rotations unwrapped over time), one step for every channel unless
// the max-error search adjusts them.
//
// Parameter block: the geometry (progressive/progressive_layout.h), varint
// channel count, one signed exponent byte per channel. Lossless DWT streams
// are SPBLF lossless under the DWT id, with no levels.
#pragma once

#include <vector>

#include "motion/skeleton.h"
#include "progressive/progressive_layout.h"

namespace motion::codecs {

// The wavelet tracks: one per channel, class 1 for rotations, 0 for positions.
ProgressiveSetup dwt_setup(const Skeleton& sk, double step, const std::vector<int>& exponents);

}  // namespace motion::codecs
