#include "cli_progress.h"

#include <unistd.h>

#include <cstdio>

#include "cli.h"
#include "cli_interrupt.h"

namespace motion::cli {

bool show_progress() { return verbosity() != Verbosity::kQuiet && isatty(fileno(stderr)) != 0; }

std::string time_left_text(double seconds) {
  char buf[48];
  if (seconds < 90) {
    std::snprintf(buf, sizeof buf, "~%.0f s left", seconds < 1 ? 1.0 : seconds);
  } else {
    std::snprintf(buf, sizeof buf, "~%.0f min left", seconds / 60);
  }
  return buf;
}

namespace {

constexpr int kBarWidth = 20;
constexpr double kTerminalPeriod = 0.1;  // seconds between redraws of the bar

}  // namespace

ProgressBar::ProgressBar(std::size_t total, std::string unit, bool terminal)
    : total_(total), unit_(std::move(unit)), terminal_(terminal) {}

std::string ProgressBar::line() const {
  const double s = seconds();
  const double rate = s > 0 ? static_cast<double>(done_) / s : 0.0;
  char buf[96];
  std::snprintf(buf, sizeof buf, "%zu/%zu %s  %.1f %s/s  ", done_, total_, unit_.c_str(), rate, unit_.c_str());
  // The items left at the rate so far.
  const std::string left = done_ >= total_ ? std::string("done")
                           : rate > 0      ? time_left_text(static_cast<double>(total_ - done_) / rate)
                                           : "";
  const int filled =
      total_
          ? static_cast<int>(static_cast<double>(kBarWidth) * static_cast<double>(done_) / static_cast<double>(total_))
          : kBarWidth;
  return "[" + std::string(static_cast<std::size_t>(filled), '#') +
         std::string(static_cast<std::size_t>(kBarWidth - filled), '-') + "]  " + buf +
         (detail_.empty() ? "" : detail_ + "  ") + left;
}

ProgressBar::~ProgressBar() { clear(); }

void ProgressBar::clear() {
  if (!drawn_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
}

void ProgressBar::draw() {
  if (!terminal_) return;
  std::fprintf(stderr, "\r\033[K%s", line().c_str());
  drawn_ = true;
  std::fflush(stderr);
  last_ = Clock::now();
}

void ProgressBar::update(std::size_t done, const std::string& detail) {
  done_ = done;
  detail_ = detail;
  const double since = std::chrono::duration<double>(Clock::now() - last_).count();
  if (since >= kTerminalPeriod || done == total_) draw();
}

void ProgressBar::message(const std::string& text) {
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  std::fprintf(stderr, "%s\n", text.c_str());
  if (drawn_) std::fprintf(stderr, "%s", line().c_str());
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (drawn_) std::fprintf(stderr, "\r\033[K%s\n", line().c_str());
  std::fflush(stderr);
  drawn_ = false;
}

EncodeProgress::EncodeProgress(const std::string& what, bool show) : what_(what), show_(show), scope_(limits_) {
  limits_.interrupted = &EncodeProgress::on_poll;
  limits_.progress = &EncodeProgress::on_round;
  limits_.context = this;
}

EncodeProgress::~EncodeProgress() {
  if (drawn_) std::fprintf(stderr, "\r\033[K");  // the line goes; the report follows
}

bool EncodeProgress::on_poll(void* self) {
  static_cast<EncodeProgress*>(self)->draw(false);
  return interrupted();
}

void EncodeProgress::on_round(void* self, const SearchProgress& p) {
  auto* me = static_cast<EncodeProgress*>(self);
  me->round_ = p;
  me->last_round_ = Clock::now();
  me->draw(true);
}

void EncodeProgress::draw(bool force) {
  if (!show_) return;
  const Clock::time_point now = Clock::now();
  if (!force && now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  const double spent = std::chrono::duration<double>(now - start_).count();
  std::string line = "motion: encoding " + what_;
  char buf[160];
  if (round_.round > 0) {
    // Each round costs about the mean so far; one more for the final encode and report.
    const double per_round = std::chrono::duration<double>(last_round_ - start_).count() / round_.round;
    const double left = per_round * (round_.rounds_left + 1) - std::chrono::duration<double>(now - last_round_).count();
    std::snprintf(buf, sizeof buf, "  round %d (~%d more)  worst %.4g / bound %.4g  %.0f s, ", round_.round,
                  round_.rounds_left, round_.worst, round_.bound, spent);
    line += buf + time_left_text(left > 0 ? left : 0);
  } else {
    std::snprintf(buf, sizeof buf, "  %.0f s", spent);
    line += buf;
  }
  std::fprintf(stderr, "\r\033[K%s", line.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace motion::cli
