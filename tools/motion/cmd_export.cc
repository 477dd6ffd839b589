// motion export DB|--cluster HOST:PORT,... NAME OUT.bvh [--from A] [--to B] [--level L] [--precision N] [--table T]
#include "cli_io.h"
#include "library_sql.h"

namespace motion::cli {
namespace {

// The one value `sql` answers for clip `name`, or an error naming the clip.
StatusOr<SqlValue> clip_value(LibrarySql& sql, const std::string& query, const std::vector<SqlValue>& params,
                              const std::string& name, const std::string& table) {
  MOTION_ASSIGN_OR_RETURN(SqlRows rows, sql.query(query, params));
  if (rows.rows.empty()) {
    return Status(ErrorCode::kInvalidArgument, sql.where() + ": no clip named '" + name + "' in " + table);
  }
  return rows.rows[0][0];
}

// With --precision: the stored stream itself (all of it), decoded here and
// printed at N decimals.
int export_at_precision(LibrarySql& sql, const Args& args, const std::vector<std::string>& operands,
                        const std::string& table, const int values[3]) {
  const std::string& name = operands[0];
  StatusOr<SqlValue> v = clip_value(sql, "SELECT clip FROM " + sql_identifier(table) + " WHERE name = ?1",
                                    {SqlValue::of_text(name)}, name, table);
  if (!v.ok()) return fail(v.status());
  const auto* data = reinterpret_cast<const std::uint8_t*>(v->bytes.data());
  const std::size_t size = v->bytes.size();
  StatusOr<StreamInfo> info = read_stream_info(data, size);
  if (!info.ok()) return fail(at_path(name, info.status()));
  const int to = args.has("--to") ? values[1] : info->frames - 1;
  StatusOr<Clip> clip = decode_stream_level(data, size, values[2], values[0], to);
  if (!clip.ok()) return fail(at_path(name, clip.status()));
  const BvhPrecision precision = output_precision(args, *info, *clip);
  note(name + ": values printed with " + precision_text(precision));
  MOTION_RETURN_IF_ERROR_CLI(write_output(operands[1], format_bvh(*clip, precision)));
  return 0;
}

}  // namespace

int run_export(const Args& args) {
  const std::string table = library_table(args);
  const std::vector<std::string> operands = library_operands(args);
  const std::string& name = operands[0];
  std::unique_ptr<LibraryDb> local;
  StatusOr<std::unique_ptr<LibrarySql>> sql = open_library(args, false, true, &local);
  if (!sql.ok()) return fail(sql.status());
  MOTION_RETURN_IF_ERROR_CLI(library_require_table(**sql, table));
  const char* params[] = {"--from", "--to", "--level"};
  const char* columns[] = {"from_frame", "to_frame", "level"};
  int values[3] = {0, 0, 0};
  std::string error;
  for (int i = 0; i < 3; ++i) {
    if (args.has(params[i]) && !parse_frame_option(args, params[i], 0, &values[i], &error))
      return fail(Status(ErrorCode::kInvalidArgument, error));
  }
  if (args.has("--precision")) return export_at_precision(**sql, args, operands, table, values);
  // The table honours from_frame / to_frame / level: only the chunks they need
  // are read, and its bvh column prints at the stream's own precision.
  std::string query = "SELECT bvh FROM " + sql_identifier(table) + " WHERE name = ?1";
  std::vector<SqlValue> bound = {SqlValue::of_text(name)};
  for (int i = 0; i < 3; ++i) {
    if (!args.has(params[i])) continue;
    query += std::string(" AND ") + columns[i] + " = ?" + std::to_string(bound.size() + 1);
    bound.push_back(SqlValue::of_integer(values[i]));
  }
  StatusOr<SqlValue> text = clip_value(**sql, query, bound, name, table);
  if (!text.ok()) return fail(text.status());
  MOTION_RETURN_IF_ERROR_CLI(write_output(operands[1], text->bytes));
  return 0;
}

}  // namespace motion::cli
