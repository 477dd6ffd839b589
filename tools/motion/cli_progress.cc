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
