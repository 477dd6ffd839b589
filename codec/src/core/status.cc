#include "motion/status.h"

namespace motion {

const char* error_code_name(ErrorCode code) {
  switch (code) {
    case ErrorCode::kOk: return "ok";
    case ErrorCode::kIo: return "io";
    case ErrorCode::kSyntax: return "syntax";
    case ErrorCode::kUnexpectedEnd: return "unexpected_end";
    case ErrorCode::kBadNumber: return "bad_number";
    case ErrorCode::kBadChannel: return "bad_channel";
    case ErrorCode::kDuplicateName: return "duplicate_name";
    case ErrorCode::kTooDeep: return "too_deep";
    case ErrorCode::kFrameCount: return "frame_count";
    case ErrorCode::kFrameTime: return "frame_time";
    case ErrorCode::kRowLength: return "row_length";
    case ErrorCode::kLimit: return "limit";
    case ErrorCode::kInvalidArgument: return "invalid_argument";
    case ErrorCode::kSkeletonMismatch: return "skeleton_mismatch";
    case ErrorCode::kUnsupported: return "unsupported";
    case ErrorCode::kBadMagic: return "bad_magic";
    case ErrorCode::kBadVersion: return "bad_version";
    case ErrorCode::kTruncated: return "truncated";
    case ErrorCode::kChecksum: return "checksum";
    case ErrorCode::kCorrupt: return "corrupt";
    case ErrorCode::kInterrupted: return "interrupted";
    case ErrorCode::kStepTooFine: return "step_too_fine";
  }
  return "unknown";
}

}  // namespace motion
