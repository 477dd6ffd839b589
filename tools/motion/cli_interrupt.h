// Ctrl-C for the `motion` command line (docs/reliability.md, "What interrupts
// what"): SIGINT sets a flag; the codec's work on every thread that holds an
// InterruptScope stops within a few thousand values with kInterrupted, the
// command cleans up (an import commits the clips it finished) and main exits
// with kExitInterrupted. A second SIGINT kills the process the usual way.
#pragma once

#include "motion/work_limits.h"

namespace motion::cli {

// 128 + SIGINT, as shells report a process stopped by Ctrl-C.
inline constexpr int kExitInterrupted = 130;

void install_interrupt_handler();
bool interrupted();

// Lets SIGINT stop the codec's work on the calling thread while it lives.
class InterruptScope {
 public:
  InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  WorkLimits limits_;
  WorkScope scope_;
};

}  // namespace motion::cli
