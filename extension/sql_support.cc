#include "sql_support.h"

namespace motion::sql {

void result_status(sqlite3_context* ctx, const Status& status) {
  const std::string message = "motion: " + status.message();
  sqlite3_result_error(ctx, message.c_str(), static_cast<int>(message.size()));
  if (status.code() == ErrorCode::kLimit) sqlite3_result_error_code(ctx, SQLITE_TOOBIG);
}

}  // namespace motion::sql
