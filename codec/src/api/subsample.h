// Internal: a clip's frames at a preview level, as a clip of their own.
#pragma once

#include "motion/skeleton.h"

namespace motion {

// Frames k x 2^level of a decoded [from, to] clip (clip frame 0 is frame
// `from`), as a clip with frame time x 2^level.
Clip subsample_clip(const Clip& clip, int from, int level);

}  // namespace motion
