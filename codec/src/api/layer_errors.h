// Internal: the error table of a layered stream (docs/format.md 15.3).
#pragma once

#include <cstdint>
#include <vector>

#include "motion/skeleton.h"
#include "motion/status.h"

namespace motion {

// Decodes `stream` (a layered progressive stream of `clip`) at every (level,
// layer), measures the max and mean position error (joints, End Sites and the
// virtual points at `shell`) against the clip's frames k x 2^level, and
// rewrites the header's error table with them (the chunks are unchanged).
Status measure_layer_errors(const Clip& clip, double shell, std::vector<std::uint8_t>* stream);

}  // namespace motion
