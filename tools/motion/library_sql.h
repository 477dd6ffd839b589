// Where the library commands (import, ls, export) run their SQL: a database file
// opened here with the extension (LibraryDb), or the leader of a dqlite cluster
// (`--cluster HOST:PORT,...`, docs/cluster.md) that runs it with the extension of
// its `motion node`. Statements and values are the same either way.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cluster_client.h"
#include "library_db.h"

namespace motion::cli {

using SqlValue = cluster::Value;
using SqlRows = cluster::Rows;

class LibrarySql {
 public:
  virtual ~LibrarySql() = default;
  // The database file's path, or "cluster HOST:PORT,..." (errors start with it).
  virtual const std::string& where() const = 0;
  virtual Status exec(const std::string& sql, const std::vector<SqlValue>& params = {}) = 0;
  virtual StatusOr<SqlRows> query(const std::string& sql, const std::vector<SqlValue>& params = {}) = 0;
  // True inside an explicit transaction (a failed statement may have ended it).
  virtual bool in_transaction() const = 0;
  // After a failed statement: ok when the failure was the leader's loss and the
  // connection now reaches a new leader (the statement may or may not be stored);
  // kUnsupported when the failure was of another kind; else why no leader answers.
  virtual Status failover() { return Status(ErrorCode::kUnsupported, "no failover"); }
  // Commits in batches (a file) or statement by statement (a cluster: each is a Raft commit).
  virtual bool batches() const { return true; }
  // The database's size in bytes after a write (0: unknown).
  virtual std::uint64_t bytes() const { return 0; }
};

// A local database (the LibraryDb outlives it).
class LocalSql : public LibrarySql {
 public:
  explicit LocalSql(LibraryDb& db) : db_(db) {}
  const std::string& where() const override { return db_.path(); }
  Status exec(const std::string& sql, const std::vector<SqlValue>& params = {}) override;
  StatusOr<SqlRows> query(const std::string& sql, const std::vector<SqlValue>& params = {}) override;
  bool in_transaction() const override;
  std::uint64_t bytes() const override;
  LibraryDb& db() { return db_; }

 private:
  StatusOr<Statement> bound(const std::string& sql, const std::vector<SqlValue>& params);
  LibraryDb& db_;
};

// The name of the database the cluster commands use on a cluster.
inline constexpr const char* kClusterDatabase = "library";

// The leader of a cluster; follows a new leader after a failover.
class ClusterSql : public LibrarySql {
 public:
  static StatusOr<std::unique_ptr<ClusterSql>> connect(const std::string& list);
  const std::string& where() const override { return where_; }
  Status exec(const std::string& sql, const std::vector<SqlValue>& params = {}) override;
  StatusOr<SqlRows> query(const std::string& sql, const std::vector<SqlValue>& params = {}) override;
  bool in_transaction() const override { return false; }
  Status failover() override;
  bool batches() const override { return false; }

 private:
  ClusterSql(std::vector<std::string> addresses, std::unique_ptr<cluster::ClusterClient> client, std::string where)
      : addresses_(std::move(addresses)), client_(std::move(client)), where_(std::move(where)) {}
  Status named(const Status& s) const;
  std::vector<std::string> addresses_;
  std::unique_ptr<cluster::ClusterClient> client_;
  std::string where_;
};

// The library a command names: `--cluster LIST` when given, else the database file
// args.positional[0] (create: made when missing; read_only: opened read-only).
StatusOr<std::unique_ptr<LibrarySql>> open_library(const Args& args, bool create, bool read_only,
                                                   std::unique_ptr<LibraryDb>* local);
// The positional arguments after the database file (all of them with --cluster).
std::vector<std::string> library_operands(const Args& args);

// True when `table` is in the schema; fails when it is there but is not a motion_library table.
StatusOr<bool> library_has_table(LibrarySql& sql, const std::string& table);
// Fails (naming the database and the table) unless `table` exists.
Status library_require_table(LibrarySql& sql, const std::string& table);
// The table's column names, hidden ones included.
StatusOr<std::vector<std::string>> library_columns(LibrarySql& sql, const std::string& table);

// A text or blob value as a string ("" for NULL).
std::string value_text(const SqlValue& v);

}  // namespace motion::cli
