#include "library_progress.h"

#include <cstdio>

#include "cli_progress.h"

namespace motion::cli {
namespace {

constexpr int kBarWidth = 20;
constexpr double kTerminalPeriod = 0.1;  // seconds between redraws of the bar

}  // namespace

ImportProgress::ImportProgress(std::size_t total, bool terminal) : total_(total), terminal_(terminal) {}

std::string ImportProgress::line() const {
  const double s = std::chrono::duration<double>(Clock::now() - start_).count();
  const double rate = s > 0 ? static_cast<double>(done_) / s : 0.0;
  const double mbs = s > 0 ? static_cast<double>(bvh_read_) / 1e6 / s : 0.0;
  const double ratio = stream_stored_ ? static_cast<double>(bvh_stored_) / static_cast<double>(stream_stored_) : 0.0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%zu/%zu clips  %.1f clips/s  %.1f MB/s  ratio %.2f  ", done_, total_, rate, mbs,
                ratio);
  // The clips left at the rate so far.
  const std::string left = done_ >= total_ ? std::string("done")
                           : rate > 0      ? time_left_text(static_cast<double>(total_ - done_) / rate)
                                           : "";
  const int filled =
      total_
          ? static_cast<int>(static_cast<double>(kBarWidth) * static_cast<double>(done_) / static_cast<double>(total_))
          : kBarWidth;
  return "[" + std::string(static_cast<std::size_t>(filled), '#') +
         std::string(static_cast<std::size_t>(kBarWidth - filled), '-') + "]  " + buf + left;
}

void ImportProgress::draw() {
  if (!terminal_) return;
  std::fprintf(stderr, "\r\033[K%s", line().c_str());
  drawn_ = true;
  std::fflush(stderr);
  last_ = Clock::now();
}

void ImportProgress::update(std::size_t done, std::size_t bvh_read, std::size_t bvh_stored, std::size_t stream_stored) {
  done_ = done;
  bvh_read_ = bvh_read;
  bvh_stored_ = bvh_stored;
  stream_stored_ = stream_stored;
  const double since = std::chrono::duration<double>(Clock::now() - last_).count();
  if (since >= kTerminalPeriod || done == total_) draw();
}

void ImportProgress::message(const std::string& text) {
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  std::fprintf(stderr, "%s\n", text.c_str());
  if (drawn_) std::fprintf(stderr, "%s", line().c_str());
  std::fflush(stderr);
}

void ImportProgress::finish() {
  if (drawn_) std::fprintf(stderr, "\r\033[K%s\n", line().c_str());
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace motion::cli
