#include "library_sql.h"

#include <cctype>
#include <filesystem>

namespace motion::cli {
namespace {

void bind_value(sqlite3_stmt* s, int i, const SqlValue& v) {
  switch (v.type) {
    case SqlValue::Type::kInteger: sqlite3_bind_int64(s, i, v.integer); break;
    case SqlValue::Type::kFloat: sqlite3_bind_double(s, i, v.real); break;
    case SqlValue::Type::kText:
      sqlite3_bind_text64(s, i, v.bytes.data(), v.bytes.size(), SQLITE_STATIC, SQLITE_UTF8);
      break;
    case SqlValue::Type::kBlob: sqlite3_bind_blob64(s, i, v.bytes.data(), v.bytes.size(), SQLITE_STATIC); break;
    case SqlValue::Type::kNull: sqlite3_bind_null(s, i); break;
  }
}

SqlValue column_value(sqlite3_stmt* s, int c) {
  switch (sqlite3_column_type(s, c)) {
    case SQLITE_INTEGER: return SqlValue::of_integer(sqlite3_column_int64(s, c));
    case SQLITE_FLOAT: return SqlValue::of_float(sqlite3_column_double(s, c));
    case SQLITE_TEXT: {
      const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(s, c));
      return SqlValue::of_text(std::string(t, static_cast<std::size_t>(sqlite3_column_bytes(s, c))));
    }
    case SQLITE_BLOB: {
      const auto* b = static_cast<const char*>(sqlite3_column_blob(s, c));
      return SqlValue::of_blob(b ? std::string(b, static_cast<std::size_t>(sqlite3_column_bytes(s, c))) : "");
    }
    default: return SqlValue::null_value();
  }
}

}  // namespace

StatusOr<Statement> LocalSql::bound(const std::string& sql, const std::vector<SqlValue>& params) {
  MOTION_ASSIGN_OR_RETURN(Statement s, db_.prepare(sql));
  for (std::size_t i = 0; i < params.size(); ++i) bind_value(s.get(), static_cast<int>(i + 1), params[i]);
  return s;
}

Status LocalSql::exec(const std::string& sql, const std::vector<SqlValue>& params) {
  if (params.empty()) return db_.exec(sql);
  MOTION_ASSIGN_OR_RETURN(Statement s, bound(sql, params));
  int rc;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
  }
  if (rc != SQLITE_DONE) return Status(ErrorCode::kIo, db_.path() + ": " + db_message(db_.handle()));
  return Status();
}

StatusOr<SqlRows> LocalSql::query(const std::string& sql, const std::vector<SqlValue>& params) {
  MOTION_ASSIGN_OR_RETURN(Statement s, bound(sql, params));
  SqlRows out;
  const int n = sqlite3_column_count(s.get());
  for (int c = 0; c < n; ++c) out.columns.emplace_back(sqlite3_column_name(s.get(), c));
  int rc;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
    cluster::Row row;
    for (int c = 0; c < n; ++c) row.push_back(column_value(s.get(), c));
    out.rows.push_back(std::move(row));
  }
  if (rc != SQLITE_DONE) return Status(ErrorCode::kIo, db_.path() + ": " + db_message(db_.handle()));
  return out;
}

bool LocalSql::in_transaction() const { return sqlite3_get_autocommit(db_.handle()) == 0; }

std::uint64_t LocalSql::bytes() const {
  std::error_code ec;
  const auto n = std::filesystem::file_size(db_.path(), ec);
  return ec ? 0 : n;
}

StatusOr<std::unique_ptr<ClusterSql>> ClusterSql::connect(const std::string& list) {
  MOTION_ASSIGN_OR_RETURN(std::vector<std::string> addresses, cluster::parse_cluster_list(list));
  const std::string where = "cluster " + list;
  StatusOr<std::unique_ptr<cluster::ClusterClient>> c = cluster::ClusterClient::connect(addresses);
  if (!c.ok()) return Status(c.status().code(), where + ": " + c.status().message());
  if (Status s = (*c)->open(kClusterDatabase); !s.ok()) return Status(s.code(), where + ": " + s.message());
  return std::unique_ptr<ClusterSql>(new ClusterSql(std::move(addresses), std::move(c).value(), where));
}

Status ClusterSql::named(const Status& s) const {
  if (s.ok()) return s;
  std::string m = s.message();
  if (m.rfind("motion: ", 0) == 0) m = m.substr(8);
  return Status(s.code(), where_ + ": " + m);
}

// How long a statement waits for the leader's other writes (another import, the dqlite shell).
constexpr int kBusyWaitMs = 30000;

Status ClusterSql::exec(const std::string& sql, const std::vector<SqlValue>& params) {
  return named(cluster::while_busy(
                   *client_, [&] { return client_->exec(sql, params); }, kBusyWaitMs)
                   .status());
}

StatusOr<SqlRows> ClusterSql::query(const std::string& sql, const std::vector<SqlValue>& params) {
  StatusOr<SqlRows> rows = cluster::while_busy(
      *client_, [&] { return client_->query(sql, params); }, kBusyWaitMs);
  if (!rows.ok()) return named(rows.status());
  return rows;
}

Status ClusterSql::failover() {
  const cluster::Failure f = client_->last_failure();
  if (f != cluster::Failure::kNotLeader && f != cluster::Failure::kUnreachable) {
    return Status(ErrorCode::kUnsupported, "no failover");
  }
  MOTION_ASSIGN_OR_RETURN(std::unique_ptr<cluster::ClusterClient> c, cluster::ClusterClient::connect(addresses_));
  MOTION_RETURN_IF_ERROR(c->open(kClusterDatabase));
  client_ = std::move(c);
  return Status();
}

StatusOr<std::unique_ptr<LibrarySql>> open_library(const Args& args, bool create, bool read_only,
                                                   std::unique_ptr<LibraryDb>* local) {
  if (args.has("--cluster")) {
    MOTION_ASSIGN_OR_RETURN(std::unique_ptr<ClusterSql> c, ClusterSql::connect(args.get("--cluster")));
    return std::unique_ptr<LibrarySql>(std::move(c));
  }
  MOTION_ASSIGN_OR_RETURN(*local, LibraryDb::open(args.positional[0], create, read_only));
  return std::unique_ptr<LibrarySql>(new LocalSql(**local));
}

std::vector<std::string> library_operands(const Args& args) {
  const std::size_t first = args.has("--cluster") ? 0 : 1;
  return std::vector<std::string>(args.positional.begin() + static_cast<std::ptrdiff_t>(first), args.positional.end());
}

StatusOr<bool> library_has_table(LibrarySql& sql, const std::string& table) {
  MOTION_ASSIGN_OR_RETURN(SqlRows rows, sql.query("SELECT sql FROM sqlite_schema WHERE type = 'table' AND name = ?1",
                                                  {SqlValue::of_text(table)}));
  if (rows.rows.empty()) return false;
  std::string text = value_text(rows.rows[0][0]);
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (text.find("using motion_library") == std::string::npos) {
    return Status(ErrorCode::kInvalidArgument, sql.where() + ": table '" + table + "' is not a motion_library table");
  }
  return true;
}

Status library_require_table(LibrarySql& sql, const std::string& table) {
  MOTION_ASSIGN_OR_RETURN(const bool present, library_has_table(sql, table));
  if (!present) return Status(ErrorCode::kIo, sql.where() + ": no table '" + table + "' (motion import creates it)");
  return Status();
}

StatusOr<std::vector<std::string>> library_columns(LibrarySql& sql, const std::string& table) {
  MOTION_ASSIGN_OR_RETURN(SqlRows rows,
                          sql.query("SELECT name FROM pragma_table_xinfo(?1)", {SqlValue::of_text(table)}));
  std::vector<std::string> out;
  for (const cluster::Row& r : rows.rows) out.push_back(value_text(r[0]));
  return out;
}

std::string value_text(const SqlValue& v) {
  switch (v.type) {
    case SqlValue::Type::kInteger: return std::to_string(v.integer);
    case SqlValue::Type::kFloat: {
      char buf[40];
      sqlite3_snprintf(sizeof buf, buf, "%!.15g", v.real);  // as SQLite turns a REAL into text
      return buf;
    }
    case SqlValue::Type::kText:
    case SqlValue::Type::kBlob: return v.bytes;
    case SqlValue::Type::kNull: return "";
  }
  return "";
}

}  // namespace motion::cli
