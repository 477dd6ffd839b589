// The progress report of `motion import` on stderr: a ProgressBar (cli_progress.h)
// redrawn in place on a terminal, with an estimate of the time left; nothing
// otherwise (or under -q).
//
//   [##########----------]  87/174 clips  21.3 clips/s  4.9 MB/s  ratio 8.41  ~4 s left
#pragma once

#include <cstddef>
#include <string>

#include "cli_progress.h"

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
  // "4.9 MB/s  ratio 8.41": BVH bytes read per second, BVH bytes per stream byte stored.
  std::string detail() const;
  ProgressBar bar_;
  std::size_t bvh_read_ = 0;
  std::size_t bvh_stored_ = 0;
  std::size_t stream_stored_ = 0;
};

}  // namespace motion::cli
