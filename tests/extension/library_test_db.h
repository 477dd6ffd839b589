// Shared by the motion_library tests (tests/extension/library_*_test.cc): a
// connection with the extension loaded, queries with any parameters, scratch
// database paths and the builtin clips' BVH.
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include "motion/bvh.h"
#include "motion/synth.h"

namespace motion_test {

// An open connection with the extension loaded.
class Db {
 public:
  explicit Db(const std::string& path, const char* vfs = nullptr) {
    EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, vfs), SQLITE_OK);
    sqlite3_db_config(db_, SQLITE_DBCONFIG_ENABLE_LOAD_EXTENSION, 1, nullptr);
    char* err = nullptr;
    EXPECT_EQ(sqlite3_load_extension(db_, MOTION_EXTENSION_PATH, "sqlite3_motion_init", &err), SQLITE_OK)
        << (err ? err : "");
    sqlite3_free(err);
  }
  ~Db() { sqlite3_close_v2(db_); }
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;
  sqlite3* get() const { return db_; }

  // Runs SQL; "" on success, else the error message.
  std::string exec(const std::string& sql) {
    char* err = nullptr;
    const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
    std::string out = rc == SQLITE_OK ? "" : (err ? err : "error");
    sqlite3_free(err);
    return out;
  }
  // Runs one statement with text/blob parameters; returns the first column of each row as text.
  std::vector<std::string> rows(const std::string& sql, const std::vector<std::string>& text = {},
                                const std::vector<std::uint8_t>* blob = nullptr, std::string* error = nullptr) {
    sqlite3_stmt* s = nullptr;
    std::vector<std::string> out;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
      if (error) *error = sqlite3_errmsg(db_);
      ADD_FAILURE_IF(!error, sql + ": " + sqlite3_errmsg(db_));
      return out;
    }
    int i = 1;
    for (const std::string& t : text)
      sqlite3_bind_text(s, i++, t.c_str(), static_cast<int>(t.size()), SQLITE_TRANSIENT);
    if (blob) sqlite3_bind_blob(s, i++, blob->data(), static_cast<int>(blob->size()), SQLITE_TRANSIENT);
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
      const unsigned char* v = sqlite3_column_text(s, 0);
      out.emplace_back(v ? reinterpret_cast<const char*>(v) : "NULL");
    }
    if (rc != SQLITE_DONE) {
      if (error) *error = sqlite3_errmsg(db_);
      ADD_FAILURE_IF(!error, sql + ": " + sqlite3_errmsg(db_));
    }
    sqlite3_finalize(s);
    return out;
  }
  // The BLOB of the first row's first column.
  std::vector<std::uint8_t> blob(const std::string& sql, const std::vector<std::string>& text = {}) {
    std::vector<std::string> hex = rows("SELECT hex((" + sql + "))", text);
    std::vector<std::uint8_t> out;
    if (hex.empty()) return out;
    for (std::size_t i = 0; i + 1 < hex[0].size(); i += 2) {
      out.push_back(static_cast<std::uint8_t>(std::stoi(hex[0].substr(i, 2), nullptr, 16)));
    }
    return out;
  }
  std::string one(const std::string& sql, const std::vector<std::string>& text = {}) {
    std::vector<std::string> r = rows(sql, text);
    return r.empty() ? "<no row>" : r[0];
  }

 private:
  static void ADD_FAILURE_IF(bool cond, const std::string& what) {
    if (cond) ADD_FAILURE() << what;
  }
  sqlite3* db_ = nullptr;
};

using Bytes = std::vector<std::uint8_t>;
// A statement parameter: an integer, text or a BLOB.
using Param = std::variant<std::int64_t, std::string, Bytes>;

// Each row of `sql` (parameters ?1.. bound from `params`), each column's text or bytes; `error` set on failure.
inline std::vector<std::vector<std::string>> select(sqlite3* db, const std::string& sql,
                                                    const std::vector<Param>& params, std::string* error) {
  std::vector<std::vector<std::string>> out;
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
    *error = sqlite3_errmsg(db);
    return out;
  }
  for (std::size_t i = 0; i < params.size(); ++i) {
    const int at = static_cast<int>(i + 1);
    if (const auto* n = std::get_if<std::int64_t>(&params[i])) sqlite3_bind_int64(s, at, *n);
    if (const auto* t = std::get_if<std::string>(&params[i]))
      sqlite3_bind_text(s, at, t->data(), static_cast<int>(t->size()), SQLITE_TRANSIENT);
    if (const auto* b = std::get_if<Bytes>(&params[i]))
      sqlite3_bind_blob(s, at, b->data(), static_cast<int>(b->size()), SQLITE_TRANSIENT);
  }
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    std::vector<std::string> row;
    for (int i = 0; i < sqlite3_column_count(s); ++i) {
      const void* p = sqlite3_column_type(s, i) == SQLITE_BLOB ? sqlite3_column_blob(s, i) : sqlite3_column_text(s, i);
      row.emplace_back(static_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(s, i)));
    }
    out.push_back(std::move(row));
  }
  if (rc != SQLITE_DONE) *error = sqlite3_errmsg(db);
  sqlite3_finalize(s);
  return out;
}

// The first column of the one row of `sql`; a failure (or no row) is reported under `what`.
inline std::string one(sqlite3* db, const std::string& sql, const std::vector<Param>& params, const std::string& what) {
  std::string error;
  std::vector<std::vector<std::string>> rows = select(db, sql, params, &error);
  EXPECT_EQ(error, "") << what << ": " << sql;
  EXPECT_EQ(rows.size(), 1u) << what << ": " << sql;
  return rows.empty() || rows[0].empty() ? std::string() : rows[0][0];
}

inline Bytes bytes_of(const std::string& s) { return Bytes(s.begin(), s.end()); }

// The scratch databases of this process, removed when it ends.
struct TempFiles {
  std::vector<std::string> paths;
  ~TempFiles() {
    std::error_code ec;
    for (const std::string& p : paths) {
      for (const char* suffix : {"", "-journal", "-wal", "-shm"}) std::filesystem::remove(p + suffix, ec);
    }
  }
};

// A fresh path in the temporary folder, one per process and name (ctest runs
// tests in parallel processes, and other builds' tests may run beside them).
inline std::string temp_db(const std::string& name) {
  namespace fs = std::filesystem;
  static TempFiles files;
  const fs::path p =
      fs::temp_directory_path() / ("motion-library-test-" + std::to_string(getpid()) + "-" + name + ".db");
  std::error_code ec;
  for (const char* suffix : {"", "-journal", "-wal", "-shm"}) fs::remove(p.string() + suffix, ec);
  files.paths.push_back(p.string());
  return p.string();
}

// A clip of the tests' libraries: synthetic motion and the options of motion_encode.
struct SynthRecipe {
  const char* name;
  motion::SynthStyle style;
  motion::SynthAction action;
  int frames;
  const char* options;  // JSON; nullptr where a test gives none (the table's options)
  std::string bvh() const { return motion::format_bvh(motion::synth_clip(style, action, frames)); }
};
// GoogleTest prints a recipe parameter by its name.
inline void PrintTo(const SynthRecipe& r, std::ostream* os) { *os << r.name; }

inline std::string builtin_bvh(const std::string& name) {
  for (const motion::SynthClip& c : motion::builtin_clips()) {
    if (c.name == name) return motion::format_bvh(c.clip);
  }
  ADD_FAILURE() << "no builtin clip " << name;
  return "";
}

}  // namespace motion_test
