// motion search DB|--cluster HOST:PORT,... JOINT [--x R] [--y R] [--z R] [--frame R] [--clip NAME] [--table T] [--json]
//
// The frames where a joint is within ranges, through motion_search (docs/sql.md):
// a range is LO..HI, LO.., ..HI or one value. A table of name, frame, x, y, z
// by default; --json an array of objects.
#include <vector>

#include "query_output.h"

namespace motion::cli {
namespace {

constexpr const char* kRangeOptions[] = {"--x", "--y", "--z", "--frame"};
constexpr const char* kRangeColumns[] = {"x", "y", "z", "frame"};

}  // namespace

int run_search(const Args& args) {
  const std::string table = library_table(args);
  const std::vector<std::string> operands = library_operands(args);
  if (operands.size() != 1) return usage_fail("search", "search takes a DB (or --cluster) and a JOINT");
  const std::string& joint = operands[0];
  std::string sql = "SELECT name, frame, x, y, z FROM motion_search(?1, ?2) WHERE 1";
  std::vector<SqlValue> params{SqlValue::of_text(table)};
  params.push_back(joint_is_index(joint) ? SqlValue::of_integer(std::stoll(joint)) : SqlValue::of_text(joint));
  for (int i = 0; i < 4; ++i) {
    if (!args.has(kRangeOptions[i])) continue;
    Range r;
    std::string error;
    if (!parse_range_option(args, kRangeOptions[i], &r, &error))
      return fail(Status(ErrorCode::kInvalidArgument, error));
    if (r.lo) {
      params.push_back(SqlValue::of_float(*r.lo));
      sql += std::string(" AND ") + kRangeColumns[i] + " >= ?" + std::to_string(params.size());
    }
    if (r.hi) {
      params.push_back(SqlValue::of_float(*r.hi));
      sql += std::string(" AND ") + kRangeColumns[i] + " <= ?" + std::to_string(params.size());
    }
  }
  if (args.has("--clip")) {
    params.push_back(SqlValue::of_text(args.get("--clip")));
    sql += " AND name = ?" + std::to_string(params.size());
  }
  sql += " ORDER BY name, frame";
  std::unique_ptr<LibraryDb> local;
  StatusOr<std::unique_ptr<LibrarySql>> db = open_library(args, false, true, &local);
  if (!db.ok()) return fail(db.status());
  MOTION_RETURN_IF_ERROR_CLI(library_require_table(**db, table));
  StatusOr<SqlRows> rows = (*db)->query(sql, params);
  if (!rows.ok()) return fail(rows.status());
  MOTION_RETURN_IF_ERROR_CLI(print_rows(*rows, args.has("--json")));
  return 0;
}

}  // namespace motion::cli
