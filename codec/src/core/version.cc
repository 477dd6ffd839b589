#include "motion/version.h"

namespace motion {

const char* version_string() { return "0.1.0"; }

}  // namespace motion
