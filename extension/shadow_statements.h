// Internal to the extension: the statements of one shadow table of a
// motion_library table, prepared on first use (SQLITE_PREPARE_PERSISTENT) and
// kept until close(); "%T" in their SQL stands for the table.
#pragma once

#include <string>
#include <vector>

#include "sql_support.h"

namespace motion::sql::library {

class ShadowStatements {
 public:
  // The statements of <table>_<suffix> in `schema`, numbered 0 .. count - 1.
  ShadowStatements(sqlite3* db, std::string schema, std::string table, const char* suffix, int count);
  ~ShadowStatements();
  ShadowStatements(const ShadowStatements&) = delete;
  ShadowStatements& operator=(const ShadowStatements&) = delete;

  void close();  // finalizes them
  void rename(std::string table);
  // Statement `which` (prepared from `sql_format` the first time), reset and its bindings cleared.
  StatusOr<sqlite3_stmt*> get(int which, const char* sql_format);
  // kIo: "<what>: <SQLite's message>".
  Status error(const std::string& what) const;

 private:
  sqlite3* db_;
  std::string schema_;
  std::string table_;
  const char* suffix_;
  std::vector<sqlite3_stmt*> stmts_;
};

}  // namespace motion::sql::library
