// The progress line of `motion encode` on a terminal's stderr: the max-error
// search's rounds, the last round's worst error against the bound, the time
// spent and an estimate of the time left, redrawn in place while it works.
//
//   motion: encoding walk.bvh  round 3 (~4 more)  worst 0.052 / bound 0.05  12 s, ~18 s left
//
// Nothing when stderr is not a terminal or under -q.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

#include "motion/work_limits.h"

namespace motion::cli {

// Whether a command shows progress: stderr is a terminal and -q is not given.
bool show_progress();

// "~18 s left", "~3 min left": an estimate of `seconds` still to go.
std::string time_left_text(double seconds);

// A bar redrawn in place on a terminal's stderr for work counted in items, with the
// rate so far and an estimate of the time left; nothing when `terminal` is false.
//
//   [##########----------]  87/174 clips  21.3 clips/s  <detail>  ~4 s left
class ProgressBar {
 public:
  // `total` items named `unit` ("clips", "files"); `terminal`: draw (show_progress()).
  ProgressBar(std::size_t total, std::string unit, bool terminal);
  // Clears a bar still drawn (an error is printed on a clean line).
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  // Clears the bar before the command writes to stdout (the next update redraws it).
  void clear();
  // After each item: items done and a detail for the line (may be empty); redrawn at
  // most every 0.1 s, and at the last item.
  void update(std::size_t done, const std::string& detail = "");
  // Prints a line (an error) without garbling the bar.
  void message(const std::string& line);
  // Leaves the bar's last state on its own line (terminals only).
  void finish();
  // The line as drawn now.
  std::string line() const;
  // Seconds since the bar was made.
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  void draw();
  std::size_t total_;
  std::string unit_;
  bool terminal_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_ = start_;
  bool drawn_ = false;
  std::size_t done_ = 0;
  std::string detail_;
};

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
