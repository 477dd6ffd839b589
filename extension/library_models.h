// One copy of each distinct skeleton per motion_library table (docs/library.md,
// "Shared skeletons"): every stream repeats its skeleton section (docs/format.md
// 3), 0.5-2 KB, a large part of a small lossy clip. Tables made since issue 13
// keep each distinct section once, as a row of <table>_model, and store each
// clip's header row without it: an 8-byte preface (u32 model id, u32 the
// section's offset in the header, little-endian) and the header less the
// section. A read puts the section back before parsing the header, whose CRC
// covers the whole: `motion` and every other read hand out complete,
// self-contained streams. Tables made before have no <table>_model and keep
// whole headers in their rows.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "motion/codec.h"
#include "shadow_statements.h"
#include "sql_support.h"

namespace motion::sql::library {

inline constexpr std::size_t kModelPreface = 8;

// CREATE TABLE of <table>_model: id, refs (the header rows that refer to it), data (the section).
std::string create_model_table_sql(const std::string& schema, const std::string& table);

// The header row of a stream whose header is `header` (info.header_bytes
// bytes, parsed as `info`), its skeleton section kept as model row `model`.
std::vector<std::uint8_t> shared_header_row(const std::uint8_t* header, const StreamInfo& info, std::uint32_t model);

// A shared header row's preface.
struct ModelReference {
  std::int64_t model = 0;
  std::size_t offset = 0;  // where the section goes back, in the header
};
// Reads the preface of a `size`-byte header row; kCorrupt (naming `what`) when it cannot be one.
StatusOr<ModelReference> read_model_reference(const std::uint8_t* row, std::size_t size, const std::string& what);

// The rows of <table>_model, with the statements to read and count them.
class ModelRows {
 public:
  ModelRows(sqlite3* db, std::string schema, std::string table);
  ~ModelRows();
  ModelRows(const ModelRows&) = delete;
  ModelRows& operator=(const ModelRows&) = delete;

  void close();  // finalizes the statements and forgets what was read
  void rename(std::string table);

  // Whether the table keeps shared skeletons (has <table>_model); asked once.
  StatusOr<bool> present();
  // The id of the row holding `section` (`size` bytes), one more reference to
  // it: a new row with refs 1, or the same bytes' row with refs + 1.
  StatusOr<std::int64_t> acquire(const std::uint8_t* section, std::size_t size);
  // One reference fewer to row `model`, removed at 0; `what` names the clip in errors.
  Status release(std::int64_t model, const std::string& what);
  // Row `model`'s section, read once until forget(); *fetched is the bytes
  // read from the table by this call (0 when it was already read).
  StatusOr<const std::vector<std::uint8_t>*> section(std::int64_t model, const std::string& what, std::size_t* fetched);
  // Forgets the sections read: each statement reads them afresh (another
  // connection may have changed the table in between).
  void forget() { sections_.clear(); }

 private:
  StatusOr<sqlite3_stmt*> statement(int which, const char* sql_format);
  Status sqlite_error(const std::string& what) const;
  // refs += delta on row `model`; whether the row is there (`what` names a failure of SQLite).
  StatusOr<bool> add_references(std::int64_t model, int delta, const std::string& what);
  // kCorrupt: `what`'s model row is missing.
  Status missing(std::int64_t model, const std::string& what) const;

  sqlite3* db_;
  std::string schema_;
  std::string table_;
  std::optional<bool> present_;
  ShadowStatements stmts_;  // of <table>_model
  std::map<std::int64_t, std::vector<std::uint8_t>> sections_;
};

}  // namespace motion::sql::library
