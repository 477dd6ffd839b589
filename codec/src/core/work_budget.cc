#include "core/work_budget.h"

#include "motion/work_limits.h"

namespace motion {
namespace {

thread_local const WorkLimits* g_limits = nullptr;
thread_local std::uint64_t g_since_poll = 0;

}  // namespace

WorkScope::WorkScope(const WorkLimits& limits) : previous_(g_limits) { g_limits = &limits; }

WorkScope::~WorkScope() { g_limits = previous_; }

namespace core {

Status check_decoded_values(std::uint64_t values, const std::string& what) {
  if (!g_limits || g_limits->max_decoded_values == 0 || values <= g_limits->max_decoded_values) return Status();
  return Status(ErrorCode::kLimit,
                what + " would hold " + std::to_string(values) + " decoded values at once, more than the limit of " +
                    std::to_string(g_limits->max_decoded_values) +
                    (g_limits->limit_source ? std::string(" (") + g_limits->limit_source + ")" : ""));
}

Status poll_interrupt(std::uint64_t work) {
  if (!g_limits || !g_limits->interrupted) return Status();
  g_since_poll += work;
  if (g_since_poll < kPollEvery) return Status();
  g_since_poll = 0;
  if (g_limits->interrupted(g_limits->context)) return Status(ErrorCode::kInterrupted, "interrupted");
  return Status();
}

void report_search_round(const SearchProgress& p) {
  if (g_limits && g_limits->progress) g_limits->progress(g_limits->context, p);
}

}  // namespace core
}  // namespace motion
