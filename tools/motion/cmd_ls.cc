// motion ls DB|--cluster HOST:PORT,... [--table T]: one CSV row per clip, by name.
#include <string>

#include "library_sql.h"

namespace motion::cli {
namespace {

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

int run_ls(const Args& args) {
  const std::string table = library_table(args);
  std::unique_ptr<LibraryDb> local;
  StatusOr<std::unique_ptr<LibrarySql>> sql = open_library(args, false, true, &local);
  if (!sql.ok()) return fail(sql.status());
  MOTION_RETURN_IF_ERROR_CLI(library_require_table(**sql, table));
  StatusOr<SqlRows> rows = (*sql)->query("SELECT name, frames, frame_time, codec, mode, levels, bytes FROM " +
                                         sql_identifier(table) + " ORDER BY name");
  if (!rows.ok()) return fail(rows.status());
  std::string out = "name,frames,frame_time,codec,mode,levels,bytes\n";
  for (const cluster::Row& r : rows->rows) {
    out += csv_field(value_text(r[0]));
    for (std::size_t c = 1; c < r.size(); ++c) out += "," + value_text(r[c]);
    out += "\n";
  }
  MOTION_RETURN_IF_ERROR_CLI(write_stdout(out));
  return 0;
}

}  // namespace motion::cli
