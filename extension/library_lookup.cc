#include "library_lookup.h"

#include <cctype>

#include "sql_statement.h"

namespace motion::sql {

StatusOr<std::string> library_table_arg(sqlite3* db, sqlite3_value* library, const char* fn) {
  const std::string prefix = std::string(fn) + ": library";
  if (sqlite3_value_type(library) != SQLITE_TEXT) {
    return Status(ErrorCode::kInvalidArgument, prefix + " must be the name of a motion_library table (TEXT), not " +
                                                   sql_type_name(sqlite3_value_type(library)));
  }
  const std::string asked(reinterpret_cast<const char*>(sqlite3_value_text(library)),
                          static_cast<std::size_t>(sqlite3_value_bytes(library)));
  Stmt st;
  MOTION_RETURN_IF_ERROR(prepare_stmt(
      db, "SELECT name, sql FROM main.sqlite_master WHERE type = 'table' AND name = ?1 COLLATE NOCASE", &st, fn));
  sqlite3_stmt* s = st.s;
  sqlite3_bind_text(s, 1, asked.c_str(), static_cast<int>(asked.size()), SQLITE_TRANSIENT);
  std::string found;
  if (sqlite3_step(s) == SQLITE_ROW) {
    const char* sql = reinterpret_cast<const char*>(sqlite3_column_text(s, 1));
    std::string lower = sql ? sql : "";
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower.find("using motion_library") != std::string::npos) {
      found = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    }
  }
  if (found.empty())
    return Status(ErrorCode::kInvalidArgument, prefix + ": no motion_library table named '" + asked + "' in main");
  return found;
}

}  // namespace motion::sql
