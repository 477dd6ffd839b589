// Internal: what the codec's loops call to honour the caller's WorkLimits
// (motion/work_limits.h; docs/reliability.md, "Resource bounds").
#pragma once

#include <cstdint>
#include <string>

#include "motion/status.h"
#include "motion/work_limits.h"

namespace motion::core {

// kLimit when holding `values` decoded values at once exceeds the thread's
// max_decoded_values; `what` names the decode in the message.
Status check_decoded_values(std::uint64_t values, const std::string& what);

// kInterrupted when the thread's interrupt hook says stop. Cheap: the hook is
// asked once per kPollEvery units of `work` reported since the last ask.
inline constexpr std::uint64_t kPollEvery = 4096;
Status poll_interrupt(std::uint64_t work = 1);

// Hands a finished round of the max-error search to the thread's progress hook.
void report_search_round(const SearchProgress& p);

}  // namespace motion::core
