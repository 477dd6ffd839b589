// Status and StatusOr: how every fallible call in the codec reports failure.
//
// A Status carries a fixed error code (the numbers are part of the tools' and
// the extension's behaviour: never renumber) and a message that says what was
// wrong and where ("line 12, column 5: expected '{'"). No exception is thrown
// by the codec for bad input.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "motion/export.h"

MOTION_API_BEGIN
namespace motion {

// Error codes. Never renumber: tests and must-fail data pin these numbers.
enum class ErrorCode : int {
  kOk = 0,
  kIo = 1,                 // a file could not be opened, read or written
  kSyntax = 2,             // unexpected token or character
  kUnexpectedEnd = 3,      // the input ends where more was expected
  kBadNumber = 4,          // not a number, NaN, infinity or out of range
  kBadChannel = 5,         // unknown channel name or wrong channel count
  kDuplicateName = 6,      // two joints share a name
  kTooDeep = 7,            // hierarchy nesting beyond the limit
  kFrameCount = 8,         // Frames: disagrees with the rows present
  kFrameTime = 9,          // Frame Time not a positive finite number
  kRowLength = 10,         // a motion row with too few or too many values
  kLimit = 11,             // a count beyond what the implementation accepts
  kInvalidArgument = 12,   // a caller passed something out of range
  kSkeletonMismatch = 13,  // two motions do not share a skeleton
  kUnsupported = 14,       // valid input this build does not handle
  kBadMagic = 15,          // not a motion stream
  kBadVersion = 16,        // a format version this build does not read
  kTruncated = 17,         // a stream ends before what it declares
  kChecksum = 18,          // a header or segment checksum does not match
  kCorrupt = 19,           // a stream field is out of range or inconsistent
  kInterrupted = 20,       // the caller's interrupt hook stopped the work (motion/work_limits.h)
  kStepTooFine = 21,       // a value is too many quantisation steps to code (the step is too fine)
};

// Short stable name of an error code ("syntax", "frame_count", ...).
const char* error_code_name(ErrorCode code);

class Status {
 public:
  Status() = default;
  Status(ErrorCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status ok_status() { return Status(); }

  bool ok() const { return code_ == ErrorCode::kOk; }
  ErrorCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "<message>" for ok()==false; "ok" otherwise.
  std::string to_string() const { return ok() ? "ok" : message_; }

 private:
  ErrorCode code_ = ErrorCode::kOk;
  std::string message_;
};

// Either a value or a non-ok Status.
template <typename T>
class StatusOr {
 public:
  StatusOr(Status status) : status_(std::move(status)) {}  // NOLINT: implicit by design
  StatusOr(T value) : value_(std::move(value)) {}          // NOLINT: implicit by design

  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }
  T& value() & { return *value_; }
  const T& value() const& { return *value_; }
  T&& value() && { return std::move(*value_); }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  T& operator*() { return *value_; }
  const T& operator*() const { return *value_; }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace motion
MOTION_API_END

#define MOTION_CONCAT_INNER(a, b) a##b
#define MOTION_CONCAT(a, b) MOTION_CONCAT_INNER(a, b)

// Returns from the enclosing function when `expr` (a Status) is not ok.
#define MOTION_RETURN_IF_ERROR(expr)                 \
  do {                                               \
    ::motion::Status motion_status_ = (expr);        \
    if (!motion_status_.ok()) return motion_status_; \
  } while (0)

// `MOTION_ASSIGN_OR_RETURN(auto x, f());` declares x from a StatusOr or returns its error.
#define MOTION_ASSIGN_OR_RETURN(lhs, expr) \
  MOTION_ASSIGN_OR_RETURN_IMPL(MOTION_CONCAT(motion_statusor_, __LINE__), lhs, expr)
#define MOTION_ASSIGN_OR_RETURN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                                 \
  if (!tmp.ok()) return tmp.status();                \
  lhs = std::move(tmp).value()
