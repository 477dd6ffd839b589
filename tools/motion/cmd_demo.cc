// motion demo [DIR]: the main job on the bundled default clips (filled in below).
#include "cli.h"

namespace motion::cli {

int run_demo(const Args&) { return 0; }

}  // namespace motion::cli
