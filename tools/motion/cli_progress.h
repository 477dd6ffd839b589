// The progress line of `motion encode` on a terminal's stderr: the max-error
// search's rounds, the last round's worst error against the bound, the time
// spent and an estimate of the time left, redrawn in place while it works.
//
//   motion: encoding walk.bvh  round 3 (~4 more)  worst 0.052 / bound 0.05  12 s, ~18 s left
//
// Nothing when stderr is not a terminal or under -q.
#pragma once

#include <chrono>
#include <string>

#include "motion/work_limits.h"

namespace motion::cli {

// Whether a command shows progress: stderr is a terminal and -q is not given.
bool show_progress();

// "~18 s left", "~3 min left": an estimate of `seconds` still to go.
std::string time_left_text(double seconds);

class EncodeProgress {
 public:
  // While it lives, the codec's polls and search rounds on this thread draw
  // the line (when `show`); Ctrl-C still interrupts.
  EncodeProgress(const std::string& what, bool show);
  ~EncodeProgress();
  EncodeProgress(const EncodeProgress&) = delete;
  EncodeProgress& operator=(const EncodeProgress&) = delete;

 private:
  using Clock = std::chrono::steady_clock;
  static bool on_poll(void* self);
  static void on_round(void* self, const SearchProgress& p);
  void draw(bool force);

  std::string what_;
  bool show_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_draw_ = start_;
  Clock::time_point last_round_ = start_;
  SearchProgress round_;
  bool drawn_ = false;
  WorkLimits limits_;
  WorkScope scope_;
};

}  // namespace motion::cli
