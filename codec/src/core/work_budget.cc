#include "core/work_budget.h"

#include "motion/work_limits.h"

namespace motion {
namespace {

// Initial-exec: static TLS, so that the loadable extension (a dlopen'ed module
// with this code inside) never goes through __tls_get_addr. LeakSanitizer's
// record of such dynamic TLS blocks goes wrong once the module is unloaded and
// crashed its end-of-process scan (g++ 12, glibc 2.36: "Tracer caught signal 11").
// 16 bytes fit glibc's surplus of static TLS for dlopen'ed modules.
__attribute__((tls_model("initial-exec"))) thread_local const WorkLimits* g_limits = nullptr;
__attribute__((tls_model("initial-exec"))) thread_local std::uint64_t g_since_poll = 0;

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
