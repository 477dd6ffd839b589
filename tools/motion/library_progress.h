// The progress report of `motion import` on stderr: a bar redrawn in place on
// a terminal, with an estimate of the time left; nothing otherwise (or under -q).
//
//   [##########----------]  87/174 clips  21.3 clips/s  4.9 MB/s  ratio 8.41  ~4 s left
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace motion::cli {

class ImportProgress {
 public:
  // `total` files; `terminal`: draw the bar (show_progress(): stderr is a tty, no -q).
  ImportProgress(std::size_t total, bool terminal);

  // After each file: files done, BVH bytes read, BVH and stream bytes of the clips stored.
  void update(std::size_t done, std::size_t bvh_read, std::size_t bvh_stored, std::size_t stream_stored);
  // Prints a line (an error) without garbling the bar.
  void message(const std::string& line);
  // Leaves the bar's last state on its own line (terminals only).
  void finish();

 private:
  std::string line() const;
  void draw();

  using Clock = std::chrono::steady_clock;
  std::size_t total_;
  bool terminal_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_ = start_;
  bool drawn_ = false;
  std::size_t done_ = 0;
  std::size_t bvh_read_ = 0;
  std::size_t bvh_stored_ = 0;
  std::size_t stream_stored_ = 0;
};

}  // namespace motion::cli
