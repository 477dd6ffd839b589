#include "library_models.h"

#include <cstring>
#include <utility>

#include "library_schema.h"

namespace motion::sql::library {
namespace {

enum Statement { kFind = 0, kAdd, kRefer, kRead, kRemove, kStatements };

void put_u32(std::uint8_t* out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::uint32_t get_u32(const std::uint8_t* in) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= std::uint32_t{in[i]} << (8 * i);
  return v;
}

}  // namespace

std::string create_model_table_sql(const std::string& schema, const std::string& table) {
  return "CREATE TABLE " + shadow_table(schema, table, "model") +
         "(id INTEGER PRIMARY KEY, refs INTEGER NOT NULL, data BLOB NOT NULL UNIQUE);";
}

std::vector<std::uint8_t> shared_header_row(const std::uint8_t* header, const StreamInfo& info, std::uint32_t model) {
  const std::size_t cut = info.skeleton_offset;
  const std::size_t resume = cut + info.skeleton_bytes;
  std::vector<std::uint8_t> row(kModelPreface + info.header_bytes - info.skeleton_bytes);
  put_u32(row.data(), model);
  put_u32(row.data() + 4, static_cast<std::uint32_t>(cut));
  std::memcpy(row.data() + kModelPreface, header, cut);
  std::memcpy(row.data() + kModelPreface + cut, header + resume, info.header_bytes - resume);
  return row;
}

StatusOr<ModelReference> read_model_reference(const std::uint8_t* row, std::size_t size, const std::string& what) {
  if (size < kModelPreface) {
    return Status(ErrorCode::kCorrupt, what + ": the stream header row is " + std::to_string(size) +
                                           " bytes, too short for its skeleton reference");
  }
  ModelReference r;
  r.model = get_u32(row);
  r.offset = get_u32(row + 4);
  if (r.offset > size - kModelPreface) {
    return Status(ErrorCode::kCorrupt, what + ": the stream header row puts its skeleton at byte " +
                                           std::to_string(r.offset) + ", past its " +
                                           std::to_string(size - kModelPreface) + " header bytes");
  }
  return r;
}

ModelRows::ModelRows(sqlite3* db, std::string schema, std::string table)
    : db_(db), schema_(schema), table_(table), stmts_(db, std::move(schema), std::move(table), "model", kStatements) {}

ModelRows::~ModelRows() { close(); }

void ModelRows::close() {
  stmts_.close();
  forget();
}

void ModelRows::rename(std::string table) {
  close();
  stmts_.rename(table);
  table_ = std::move(table);
  present_.reset();
}

Status ModelRows::sqlite_error(const std::string& what) const { return stmts_.error(what); }

StatusOr<sqlite3_stmt*> ModelRows::statement(int which, const char* sql_format) {
  return stmts_.get(which, sql_format);
}

StatusOr<bool> ModelRows::present() {
  if (!present_) {
    sqlite3_stmt* s = nullptr;
    const std::string sql =
        "SELECT count(*) FROM " + quote_identifier(schema_) + ".sqlite_master WHERE type = 'table' AND name = ?1";
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
      return sqlite_error("looking up " + table_ + "_model");
    }
    const std::string name = table_ + "_model";
    sqlite3_bind_text(s, 1, name.c_str(), -1, SQLITE_TRANSIENT);
    const int rc = sqlite3_step(s);
    const bool has = rc == SQLITE_ROW && sqlite3_column_int(s, 0) > 0;
    sqlite3_finalize(s);
    if (rc != SQLITE_ROW) return sqlite_error("looking up " + table_ + "_model");
    present_ = has;
  }
  return *present_;
}

StatusOr<std::int64_t> ModelRows::acquire(const std::uint8_t* section, std::size_t size) {
  MOTION_ASSIGN_OR_RETURN(sqlite3_stmt * find, statement(kFind, "SELECT id FROM %T WHERE data = ?1"));
  sqlite3_bind_blob64(find, 1, section, size, SQLITE_STATIC);
  int rc = sqlite3_step(find);
  if (rc == SQLITE_ROW) {
    const std::int64_t id = sqlite3_column_int64(find, 0);
    sqlite3_reset(find);
    StatusOr<bool> counted = add_references(id, 1, "counting a reference to a shared skeleton");
    if (!counted.ok()) return counted.status();
    return id;
  }
  if (rc != SQLITE_DONE) return sqlite_error("looking up a shared skeleton");
  sqlite3_reset(find);
  MOTION_ASSIGN_OR_RETURN(sqlite3_stmt * add, statement(kAdd, "INSERT INTO %T(refs, data) VALUES(1, ?1) RETURNING id"));
  sqlite3_bind_blob64(add, 1, section, size, SQLITE_STATIC);
  if (sqlite3_step(add) != SQLITE_ROW) return sqlite_error("storing a shared skeleton");
  const std::int64_t id = sqlite3_column_int64(add, 0);
  if (sqlite3_step(add) != SQLITE_DONE) return sqlite_error("storing a shared skeleton");
  sqlite3_reset(add);
  if (id < 1 || id > std::int64_t{0xFFFFFFFF}) {
    return Status(ErrorCode::kLimit, "shared skeleton row " + std::to_string(id) + " is outside 1..4294967295");
  }
  return id;
}

StatusOr<bool> ModelRows::add_references(std::int64_t model, int delta, const std::string& what) {
  MOTION_ASSIGN_OR_RETURN(sqlite3_stmt * refer, statement(kRefer, "UPDATE %T SET refs = refs + ?2 WHERE id = ?1"));
  sqlite3_bind_int64(refer, 1, model);
  sqlite3_bind_int64(refer, 2, delta);
  if (sqlite3_step(refer) != SQLITE_DONE) return sqlite_error(what);
  const bool changed = sqlite3_changes(db_) > 0;
  sqlite3_reset(refer);
  return changed;
}

Status ModelRows::missing(std::int64_t model, const std::string& what) const {
  return Status(ErrorCode::kCorrupt,
                what + ": its shared skeleton (row " + std::to_string(model) + " of " + table_ + "_model) is missing");
}

Status ModelRows::release(std::int64_t model, const std::string& what) {
  MOTION_ASSIGN_OR_RETURN(const bool counted, add_references(model, -1, what + ": releasing its shared skeleton"));
  if (!counted) return missing(model, what);
  MOTION_ASSIGN_OR_RETURN(sqlite3_stmt * remove, statement(kRemove, "DELETE FROM %T WHERE id = ?1 AND refs <= 0"));
  sqlite3_bind_int64(remove, 1, model);
  if (sqlite3_step(remove) != SQLITE_DONE) return sqlite_error(what + ": removing its shared skeleton");
  sqlite3_reset(remove);
  sections_.erase(model);
  return Status();
}

StatusOr<const std::vector<std::uint8_t>*> ModelRows::section(std::int64_t model, const std::string& what,
                                                              std::size_t* fetched) {
  *fetched = 0;
  auto known = sections_.find(model);
  if (known != sections_.end()) return &known->second;
  MOTION_ASSIGN_OR_RETURN(sqlite3_stmt * read, statement(kRead, "SELECT data FROM %T WHERE id = ?1"));
  sqlite3_bind_int64(read, 1, model);
  const int rc = sqlite3_step(read);
  if (rc == SQLITE_DONE) return missing(model, what);
  if (rc != SQLITE_ROW) return sqlite_error(what + ": reading its shared skeleton");
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(read, 0));
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(read, 0));
  std::vector<std::uint8_t>& kept = sections_[model];
  kept.assign(data, data + size);
  sqlite3_reset(read);
  *fetched = size;
  return &kept;
}

}  // namespace motion::sql::library
