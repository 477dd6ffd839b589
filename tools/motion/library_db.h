// The `motion` commands that use a library database (import, ls, export,
// bench library): opening it with the extension loaded, and small SQLite helpers.
//
// The extension is build/lib/motion.so beside build/bin/motion (found through
// /proc/self/exe, ../lib/motion.so), or the file named by $MOTION_EXTENSION.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cli.h"

namespace motion::cli {

// The table the commands use unless --table names another.
inline constexpr const char* kDefaultLibraryTable = "library";

// Where the extension is: $MOTION_EXTENSION, else <this executable's folder>/../lib/motion.so.
std::string extension_path();

// An open database connection with the extension loaded; closed on destruction.
class LibraryDb {
 public:
  // Opens `path` (create: created if missing, else it must exist; read_only:
  // opened read-only). `vfs` selects a registered VFS (nullptr: the default).
  static StatusOr<std::unique_ptr<LibraryDb>> open(const std::string& path, bool create, bool read_only,
                                                   const char* vfs = nullptr);
  ~LibraryDb();
  LibraryDb(const LibraryDb&) = delete;
  LibraryDb& operator=(const LibraryDb&) = delete;

  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }
  // Runs SQL without results; errors name the database.
  Status exec(const std::string& sql);
  // Prepares one statement (finalized by the returned holder).
  StatusOr<std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)>> prepare(const std::string& sql);
  // "path: <what>: <sqlite's message>".
  Status error(const std::string& what) const;
  // True when `table` is in the schema; fails when it is there but is not a motion_library table.
  StatusOr<bool> has_table(const std::string& table);
  // Fails (naming the database and the table) unless `table` exists.
  Status require_table(const std::string& table);
  // The table's column names, hidden ones included.
  StatusOr<std::vector<std::string>> columns(const std::string& table);

 private:
  LibraryDb(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  sqlite3* db_;
  std::string path_;
};

using Statement = std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)>;

// "x" with inner quotes doubled, in double quotes.
std::string sql_identifier(const std::string& name);
// `--table T` or the default.
std::string library_table(const Args& args);
// sqlite3_errmsg without the extension's "motion: " prefix (the CLI adds its own).
std::string db_message(sqlite3* db);
// A text column of the current row ("" for NULL).
std::string column_text(sqlite3_stmt* s, int col);
// Whether a joint as a user gives it is a node index (digits alone, as motion_joints' id)
// rather than a name: motion_search takes either.
inline bool joint_is_index(const std::string& joint) {
  return !joint.empty() && joint.size() < 10 && joint.find_first_not_of("0123456789") == std::string::npos;
}

// The commands.
int run_import(const Args& args);
int run_ls(const Args& args);
int run_export(const Args& args);
int run_search(const Args& args);   // cmd_search.cc
int run_nearest(const Args& args);  // cmd_nearest.cc
// `motion bench library PATH...`: the counting-VFS benchmark (bench_library.cc).
int bench_library(const Args& args, const std::vector<std::string>& files);

}  // namespace motion::cli
