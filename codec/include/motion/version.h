// The library's version.
#pragma once

#include "motion/export.h"

MOTION_API_BEGIN
namespace motion {

// "0.1.0": the codec library's version (the stream format has its own number).
const char* version_string();

}  // namespace motion
MOTION_API_END
