#include "sql_support.h"

#include <charconv>
#include <cmath>
#include <limits>

namespace motion::sql {

void result_status(sqlite3_context* ctx, const Status& status) {
  const std::string message = "motion: " + status.message();
  sqlite3_result_error(ctx, message.c_str(), static_cast<int>(message.size()));
  if (status.code() == ErrorCode::kLimit) sqlite3_result_error_code(ctx, SQLITE_TOOBIG);
  if (status.code() == ErrorCode::kInterrupted) sqlite3_result_error_code(ctx, SQLITE_INTERRUPT);
}

namespace {

// The shortest text that reads back as `d` ("1.5", "1e+20").
std::string shortest(double d) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, d);
  return std::string(buf, r.ptr);
}

}  // namespace

const char* sql_type_name(int type) {
  switch (type) {
    case SQLITE_INTEGER: return "an INTEGER";
    case SQLITE_FLOAT: return "a REAL";
    case SQLITE_TEXT: return "TEXT";
    case SQLITE_BLOB: return "a BLOB";
    default: return "NULL";
  }
}

namespace {

StatusOr<Bytes> bytes_arg(sqlite3_value* v, const char* what, const char* wanted) {
  const int type = sqlite3_value_type(v);
  if (type != SQLITE_BLOB && type != SQLITE_TEXT) {
    return Status(ErrorCode::kInvalidArgument,
                  std::string(what) + " must be " + wanted + ", not " + sql_type_name(type));
  }
  Bytes b;
  // sqlite3_value_blob before sqlite3_value_bytes, as the SQLite documentation advises.
  b.data = static_cast<const std::uint8_t*>(sqlite3_value_blob(v));
  b.size = b.data == nullptr ? 0 : static_cast<std::size_t>(sqlite3_value_bytes(v));
  return b;
}

}  // namespace

StatusOr<Bytes> stream_arg(sqlite3_value* v, const char* what) { return bytes_arg(v, what, "a motion BLOB"); }

StatusOr<Bytes> text_arg(sqlite3_value* v, const char* what) { return bytes_arg(v, what, "TEXT or a BLOB"); }

StatusOr<int> int_arg(sqlite3_value* v, const char* name) {
  const int type = sqlite3_value_type(v);
  if (type == SQLITE_INTEGER) {
    const sqlite3_int64 i = sqlite3_value_int64(v);
    if (i >= std::numeric_limits<int>::min() && i <= std::numeric_limits<int>::max()) return static_cast<int>(i);
    return Status(ErrorCode::kInvalidArgument, std::string(name) + " " + std::to_string(i) + " is out of range");
  }
  if (type == SQLITE_FLOAT) {
    const double d = sqlite3_value_double(v);
    if (d != std::floor(d) || !std::isfinite(d)) {
      return Status(ErrorCode::kInvalidArgument, std::string(name) + " must be an integer, not " + shortest(d));
    }
    if (std::fabs(d) > std::numeric_limits<int>::max()) {
      return Status(ErrorCode::kInvalidArgument, std::string(name) + " " + shortest(d) + " is out of range");
    }
    return static_cast<int>(d);
  }
  return Status(ErrorCode::kInvalidArgument, std::string(name) + " must be an INTEGER, not " + sql_type_name(type));
}

std::size_t length_limit(sqlite3* db) {
  const int limit = sqlite3_limit(db, SQLITE_LIMIT_LENGTH, -1);
  return limit < 0 ? 0 : static_cast<std::size_t>(limit);
}

Status check_length(sqlite3* db, std::size_t bytes, const char* what) {
  const std::size_t limit = length_limit(db);
  if (bytes <= limit) return Status();
  return Status(ErrorCode::kLimit, std::string(what) + " would take at least " + std::to_string(bytes) +
                                       " bytes, over this connection's SQLITE_LIMIT_LENGTH of " +
                                       std::to_string(limit));
}

void result_blob(sqlite3_context* ctx, const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() > length_limit(sqlite3_context_db_handle(ctx))) {
    sqlite3_result_error_toobig(ctx);
    return;
  }
  sqlite3_result_blob64(ctx, bytes.data(), bytes.size(), SQLITE_TRANSIENT);
}

void result_text(sqlite3_context* ctx, std::string_view text) {
  if (text.size() > length_limit(sqlite3_context_db_handle(ctx))) {
    sqlite3_result_error_toobig(ctx);
    return;
  }
  sqlite3_result_text64(ctx, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
}

int vtab_status(sqlite3_vtab* vtab, const Status& status) {
  sqlite3_free(vtab->zErrMsg);
  vtab->zErrMsg = sqlite3_mprintf("motion: %s", status.message().c_str());
  if (status.code() == ErrorCode::kInterrupted) return SQLITE_INTERRUPT;
  return status.code() == ErrorCode::kLimit ? SQLITE_TOOBIG : SQLITE_ERROR;
}

}  // namespace motion::sql
