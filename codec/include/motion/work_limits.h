// Bounds on the work of a call into the codec, set by the caller for its
// thread (docs/reliability.md, "Resource bounds"):
//
//   motion::WorkLimits limits;
//   limits.max_decoded_values = 1 << 20;             // values held decoded at once
//   limits.interrupted = [](void* flag) { return static_cast<std::atomic<bool>*>(flag)->load(); };
//   limits.context = &stop;
//   motion::WorkScope scope(limits);                 // until the end of the block
//   StatusOr<Clip> clip = motion::decode_stream(data, size);   // kLimit or kInterrupted
//
// Without a scope nothing is limited. A decode that would hold more decoded
// values at once than max_decoded_values fails with kLimit before it
// allocates them; long work (decoding, encoding, the max-error search, BVH
// parsing) polls `interrupted` every few thousand values and fails with
// kInterrupted when it returns true. The max-error search also calls
// `progress` after each of its rounds (a progress bar's ETA rides on it and on
// the polls). Scopes nest; the innermost one applies.
#pragma once

#include <cstdint>

#include "motion/export.h"

MOTION_API_BEGIN
namespace motion {

// Where the max-error search stands after a round.
struct SearchProgress {
  int round = 0;        // rounds done (1-based)
  int rounds_left = 0;  // an estimate of the rounds still to run (the search stops 4
                        // rounds after its best stream, or at its last round)
  double worst = 0.0;   // the round's worst position or shell error
  double bound = 0.0;   // the bound searched for
};

struct WorkLimits {
  // Decoded values (doubles) a decode may hold at once; 0: no limit.
  std::uint64_t max_decoded_values = 0;
  // Where the limit comes from, for the message ("SQLITE_LIMIT_LENGTH / 8"). May be null.
  const char* limit_source = nullptr;
  // Polled during long work; true stops it with kInterrupted. May be null.
  bool (*interrupted)(void* context) = nullptr;
  void* context = nullptr;
  // Called after each round of the max-error search (same context). May be null.
  void (*progress)(void* context, const SearchProgress& p) = nullptr;
};

// Installs `limits` for the calling thread until destroyed (then the enclosing
// scope's limits apply again). `limits` must outlive the scope.
class WorkScope {
 public:
  explicit WorkScope(const WorkLimits& limits);
  ~WorkScope();
  WorkScope(const WorkScope&) = delete;
  WorkScope& operator=(const WorkScope&) = delete;

 private:
  const WorkLimits* previous_;
};

}  // namespace motion
MOTION_API_END
