// motion ls DB [--table T]: one CSV row per clip, by name.
#include <string>

#include "library_db.h"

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
  StatusOr<std::unique_ptr<LibraryDb>> db = LibraryDb::open(args.positional[0], false, true);
  if (!db.ok()) return fail(db.status());
  MOTION_RETURN_IF_ERROR_CLI((*db)->require_table(table));
  StatusOr<Statement> s = (*db)->prepare("SELECT name, frames, frame_time, codec, mode, levels, bytes FROM " +
                                         sql_identifier(table) + " ORDER BY name");
  if (!s.ok()) return fail(s.status());
  std::string out = "name,frames,frame_time,codec,mode,levels,bytes\n";
  int rc;
  while ((rc = sqlite3_step(s->get())) == SQLITE_ROW) {
    out += csv_field(column_text(s->get(), 0));
    for (int c = 1; c < 7; ++c) out += "," + column_text(s->get(), c);
    out += "\n";
  }
  if (rc != SQLITE_DONE) return fail((*db)->error("listing " + table));
  MOTION_RETURN_IF_ERROR_CLI(write_stdout(out));
  return 0;
}

}  // namespace motion::cli
