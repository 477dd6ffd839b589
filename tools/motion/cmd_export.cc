// motion export DB NAME OUT.bvh [--from A] [--to B] [--level L] [--table T]
#include <fstream>

#include "library_db.h"

namespace motion::cli {

int run_export(const Args& args) {
  const std::string table = library_table(args);
  const std::string& name = args.positional[1];
  const std::string& out_path = args.positional[2];
  StatusOr<std::unique_ptr<LibraryDb>> db = LibraryDb::open(args.positional[0], false, true);
  if (!db.ok()) return fail(db.status());
  MOTION_RETURN_IF_ERROR_CLI((*db)->require_table(table));
  // The table honours from_frame / to_frame / level: only the chunks they need are read.
  std::string sql = "SELECT bvh FROM " + sql_identifier(table) + " WHERE name = ?1";
  const char* params[] = {"--from", "--to", "--level"};
  const char* columns[] = {"from_frame", "to_frame", "level"};
  int values[3] = {0, 0, 0};
  std::string error;
  for (int i = 0; i < 3; ++i) {
    if (!args.has(params[i])) continue;
    if (!parse_frame_option(args, params[i], 0, &values[i], &error))
      return fail(Status(ErrorCode::kInvalidArgument, error));
    sql += std::string(" AND ") + columns[i] + " = ?" + std::to_string(2 + i);
  }
  StatusOr<Statement> s = (*db)->prepare(sql);
  if (!s.ok()) return fail(s.status());
  sqlite3_bind_text(s->get(), 1, name.c_str(), -1, SQLITE_TRANSIENT);
  for (int i = 0; i < 3; ++i) {
    if (args.has(params[i])) sqlite3_bind_int(s->get(), 2 + i, values[i]);
  }
  const int rc = sqlite3_step(s->get());
  if (rc == SQLITE_DONE) {
    return fail(Status(ErrorCode::kInvalidArgument, args.positional[0] + ": no clip named '" + name + "' in " + table));
  }
  if (rc != SQLITE_ROW) return fail(Status(ErrorCode::kIo, args.positional[0] + ": " + db_message((*db)->handle())));
  std::ofstream f(out_path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(sqlite3_column_text(s->get(), 0)), sqlite3_column_bytes(s->get(), 0));
  f.close();
  if (!f) return fail(Status(ErrorCode::kIo, out_path + ": write error"));
  return 0;
}

}  // namespace motion::cli
