// motion search DB JOINT [--x R] [--y R] [--z R] [--frame R] [--clip NAME] [--table T] [--json]
//
// The frames where a joint is within ranges, through motion_search (docs/sql.md):
// a range is LO..HI, LO.., ..HI or one value. A table of name, frame, x, y, z
// by default; --json an array of objects.
#include <vector>

#include "library_db.h"
#include "query_output.h"

namespace motion::cli {
namespace {

constexpr const char* kRangeOptions[] = {"--x", "--y", "--z", "--frame"};
constexpr const char* kRangeColumns[] = {"x", "y", "z", "frame"};

}  // namespace

int run_search(const Args& args) {
  const std::string table = library_table(args);
  const std::string& path = args.positional[0];
  const std::string& joint = args.positional[1];
  std::string sql = "SELECT name, frame, x, y, z FROM motion_search(?1, ?2) WHERE 1";
  std::vector<double> values;
  for (int i = 0; i < 4; ++i) {
    if (!args.has(kRangeOptions[i])) continue;
    Range r;
    std::string error;
    if (!parse_range_option(args, kRangeOptions[i], &r, &error))
      return fail(Status(ErrorCode::kInvalidArgument, error));
    if (r.lo) {
      values.push_back(*r.lo);
      sql += std::string(" AND ") + kRangeColumns[i] + " >= ?" + std::to_string(2 + values.size());
    }
    if (r.hi) {
      values.push_back(*r.hi);
      sql += std::string(" AND ") + kRangeColumns[i] + " <= ?" + std::to_string(2 + values.size());
    }
  }
  if (args.has("--clip")) sql += " AND name = ?" + std::to_string(3 + values.size());
  sql += " ORDER BY name, frame";
  StatusOr<std::unique_ptr<LibraryDb>> db = LibraryDb::open(path, false, true);
  if (!db.ok()) return fail(db.status());
  MOTION_RETURN_IF_ERROR_CLI((*db)->require_table(table));
  StatusOr<Statement> s = (*db)->prepare(sql);
  if (!s.ok()) return fail(s.status());
  sqlite3_bind_text(s->get(), 1, table.c_str(), -1, SQLITE_TRANSIENT);
  // A joint of digits alone is a node index (motion_joints' id), as in SQL.
  const bool index = !joint.empty() && joint.find_first_not_of("0123456789") == std::string::npos && joint.size() < 10;
  if (index) {
    sqlite3_bind_int64(s->get(), 2, std::stoll(joint));
  } else {
    sqlite3_bind_text(s->get(), 2, joint.c_str(), -1, SQLITE_TRANSIENT);
  }
  for (std::size_t i = 0; i < values.size(); ++i) sqlite3_bind_double(s->get(), static_cast<int>(3 + i), values[i]);
  if (args.has("--clip")) {
    sqlite3_bind_text(s->get(), static_cast<int>(3 + values.size()), args.get("--clip").c_str(), -1, SQLITE_TRANSIENT);
  }
  MOTION_RETURN_IF_ERROR_CLI(print_rows((*db)->handle(), s->get(), args.has("--json"), path));
  return 0;
}

}  // namespace motion::cli
