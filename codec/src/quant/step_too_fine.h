// Internal: the error of a value too large for its quantisation step (the
// coded integers stay below 2^48 for wavelet coefficients, 4e15 for IKBP
// residuals, 2e15 for the channel engine's and IBKF's values). In step mode it reaches the caller; the max-error search
// ends at it and keeps the coarser stream it had, or the lossless one (api/encode_clip.cc), as it does when its step
// falls below 1e-12.
#pragma once

#include <charconv>
#include <string>

#include "motion/status.h"

namespace motion::codecs {

// kStepTooFine: "<what> is <limit> or more steps of <step>: the step is too fine for this clip".
inline Status step_too_fine(const std::string& what, const char* limit, double step) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, step);
  return Status(ErrorCode::kStepTooFine, what + " is " + limit + " or more steps of " + std::string(buf, r.ptr) +
                                             ": the step is too fine for this clip");
}

}  // namespace motion::codecs
