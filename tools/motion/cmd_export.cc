// motion export DB NAME OUT.bvh [--from A] [--to B] [--level L] [--precision N] [--table T]
#include "cli_io.h"
#include "library_db.h"

namespace motion::cli {
namespace {

// With --precision: the stored stream itself (all of it), decoded here and
// printed at N decimals.
int export_at_precision(LibraryDb& db, const Args& args, const std::string& table, const int values[3]) {
  StatusOr<Statement> s = db.prepare("SELECT clip FROM " + sql_identifier(table) + " WHERE name = ?1");
  if (!s.ok()) return fail(s.status());
  const std::string& name = args.positional[1];
  sqlite3_bind_text(s->get(), 1, name.c_str(), -1, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(s->get());
  if (rc == SQLITE_DONE) {
    return fail(Status(ErrorCode::kInvalidArgument, args.positional[0] + ": no clip named '" + name + "' in " + table));
  }
  if (rc != SQLITE_ROW) return fail(Status(ErrorCode::kIo, args.positional[0] + ": " + db_message(db.handle())));
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(s->get(), 0));
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(s->get(), 0));
  StatusOr<StreamInfo> info = read_stream_info(data, size);
  if (!info.ok()) return fail(at_path(name, info.status()));
  const int to = args.has("--to") ? values[1] : info->frames - 1;
  StatusOr<Clip> clip = decode_stream_level(data, size, values[2], values[0], to);
  if (!clip.ok()) return fail(at_path(name, clip.status()));
  const BvhPrecision precision = output_precision(args, *info, *clip);
  note(name + ": values printed with " + precision_text(precision));
  MOTION_RETURN_IF_ERROR_CLI(write_output(args.positional[2], format_bvh(*clip, precision)));
  return 0;
}

}  // namespace

int run_export(const Args& args) {
  const std::string table = library_table(args);
  const std::string& name = args.positional[1];
  const std::string& out_path = args.positional[2];
  StatusOr<std::unique_ptr<LibraryDb>> db = LibraryDb::open(args.positional[0], false, true);
  if (!db.ok()) return fail(db.status());
  MOTION_RETURN_IF_ERROR_CLI((*db)->require_table(table));
  const char* params[] = {"--from", "--to", "--level"};
  const char* columns[] = {"from_frame", "to_frame", "level"};
  int values[3] = {0, 0, 0};
  std::string error;
  for (int i = 0; i < 3; ++i) {
    if (args.has(params[i]) && !parse_frame_option(args, params[i], 0, &values[i], &error))
      return fail(Status(ErrorCode::kInvalidArgument, error));
  }
  if (args.has("--precision")) return export_at_precision(**db, args, table, values);
  // The table honours from_frame / to_frame / level: only the chunks they need
  // are read, and its bvh column prints at the stream's own precision.
  std::string sql = "SELECT bvh FROM " + sql_identifier(table) + " WHERE name = ?1";
  for (int i = 0; i < 3; ++i) {
    if (args.has(params[i])) sql += std::string(" AND ") + columns[i] + " = ?" + std::to_string(2 + i);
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
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(s->get(), 0));
  MOTION_RETURN_IF_ERROR_CLI(write_output(out_path, std::string_view(text, sqlite3_column_bytes(s->get(), 0))));
  return 0;
}

}  // namespace motion::cli
