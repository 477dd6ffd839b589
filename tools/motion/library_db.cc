#include "library_db.h"

#include <cstdlib>
#include <filesystem>
#include <utility>

#include "library_sql.h"

namespace motion::cli {

std::string extension_path() {
  if (const char* env = std::getenv("MOTION_EXTENSION"); env && *env) return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "motion.so";
  return (exe.parent_path().parent_path() / "lib" / "motion.so").string();
}

StatusOr<std::unique_ptr<LibraryDb>> LibraryDb::open(const std::string& path, bool create, bool read_only,
                                                     const char* vfs) {
  std::error_code ec;
  if (!create && !std::filesystem::is_regular_file(path, ec)) {
    return Status(ErrorCode::kIo, path + ": no such database");
  }
  const int flags = read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0));
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &db, flags, vfs);
  std::unique_ptr<LibraryDb> out(new LibraryDb(db, path));
  if (rc != SQLITE_OK) return out->error("cannot open");
  sqlite3_busy_timeout(db, 5000);
  sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_LOAD_EXTENSION, 1, nullptr);
  const std::string ext = extension_path();
  char* err = nullptr;
  if (sqlite3_load_extension(db, ext.c_str(), "sqlite3_motion_init", &err) != SQLITE_OK) {
    Status s(ErrorCode::kIo, "cannot load the SQLite extension " + ext + ": " + (err ? err : "unknown error") +
                                 " (set MOTION_EXTENSION to its path)");
    sqlite3_free(err);
    return s;
  }
  sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_LOAD_EXTENSION, 0, nullptr);
  return out;
}

LibraryDb::~LibraryDb() { sqlite3_close_v2(db_); }

Status LibraryDb::error(const std::string& what) const {
  return Status(ErrorCode::kIo, path_ + ": " + what + ": " + db_message(db_));
}

Status LibraryDb::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    Status s(ErrorCode::kIo, path_ + ": " + (err ? std::string(err) : db_message(db_)));
    sqlite3_free(err);
    return s;
  }
  return Status();
}

StatusOr<Statement> LibraryDb::prepare(const std::string& sql) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) return error("preparing '" + sql + "'");
  return Statement(s, sqlite3_finalize);
}

StatusOr<bool> LibraryDb::has_table(const std::string& table) {
  LocalSql sql(*this);
  return library_has_table(sql, table);
}

Status LibraryDb::require_table(const std::string& table) {
  LocalSql sql(*this);
  return library_require_table(sql, table);
}

StatusOr<std::vector<std::string>> LibraryDb::columns(const std::string& table) {
  LocalSql sql(*this);
  return library_columns(sql, table);
}

std::string sql_identifier(const std::string& name) {
  std::string q = "\"";
  for (char c : name) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string library_table(const Args& args) { return args.get("--table", kDefaultLibraryTable); }

std::string db_message(sqlite3* db) {
  std::string m = db ? sqlite3_errmsg(db) : "out of memory";
  return m.rfind("motion: ", 0) == 0 ? m.substr(8) : m;
}

std::string column_text(sqlite3_stmt* s, int col) {
  const unsigned char* t = sqlite3_column_text(s, col);
  return t ? reinterpret_cast<const char*>(t) : "";
}

}  // namespace motion::cli
