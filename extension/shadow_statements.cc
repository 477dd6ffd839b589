#include "shadow_statements.h"

#include <utility>

#include "library_schema.h"

namespace motion::sql::library {

ShadowStatements::ShadowStatements(sqlite3* db, std::string schema, std::string table, const char* suffix, int count)
    : db_(db), schema_(std::move(schema)), table_(std::move(table)), suffix_(suffix),
      stmts_(static_cast<std::size_t>(count), nullptr) {}

ShadowStatements::~ShadowStatements() { close(); }

void ShadowStatements::close() {
  for (sqlite3_stmt*& s : stmts_) {
    sqlite3_finalize(s);
    s = nullptr;
  }
}

void ShadowStatements::rename(std::string table) {
  close();
  table_ = std::move(table);
}

Status ShadowStatements::error(const std::string& what) const {
  return Status(ErrorCode::kIo, what + ": " + sqlite3_errmsg(db_));
}

StatusOr<sqlite3_stmt*> ShadowStatements::get(int which, const char* sql_format) {
  sqlite3_stmt*& s = stmts_[static_cast<std::size_t>(which)];
  if (s == nullptr) {
    std::string sql = sql_format;
    sql.replace(sql.find("%T"), 2, shadow_table(schema_, table_, suffix_));
    if (sqlite3_prepare_v3(db_, sql.c_str(), -1, SQLITE_PREPARE_PERSISTENT, &s, nullptr) != SQLITE_OK) {
      s = nullptr;
      return error("preparing '" + sql + "'");
    }
  }
  sqlite3_reset(s);
  sqlite3_clear_bindings(s);
  return s;
}

}  // namespace motion::sql::library
