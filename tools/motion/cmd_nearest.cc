// motion nearest DB|--cluster HOST:PORT,... CLIP FRAME [-k K] [--exclude clip|N] [--table T] [--json]
//
// The K frames of the library whose pose is nearest to frame FRAME of clip
// CLIP, through motion_nearest (docs/sql.md, docs/pose.md): a table of name,
// frame, distance (in skeleton heights) by default; --json an array of objects.
#include "query_output.h"

namespace motion::cli {

int run_nearest(const Args& args) {
  const std::string table = library_table(args);
  const std::vector<std::string> operands = library_operands(args);
  if (operands.size() != 2) return usage_fail("nearest", "nearest takes a DB (or --cluster), a CLIP and a FRAME");
  const std::string& clip = operands[0];
  int frame = 0;
  int k = 10;
  std::string error;
  Args frame_arg;
  frame_arg.options["FRAME"] = operands[1];
  if (!parse_frame_option(frame_arg, "FRAME", 0, &frame, &error) ||
      (args.has("--k") && !parse_frame_option(args, "--k", 10, &k, &error))) {
    return fail(Status(ErrorCode::kInvalidArgument, error));
  }
  const std::string exclude = args.get("--exclude");
  int window = -1;
  if (args.has("--exclude") && exclude != "clip" && !parse_frame_option(args, "--exclude", 0, &window, &error)) {
    return fail(
        Status(ErrorCode::kInvalidArgument, "--exclude takes 'clip' or a frame window N >= 0, not '" + exclude + "'"));
  }
  std::vector<SqlValue> params{SqlValue::of_text(table), SqlValue::of_text(clip), SqlValue::of_integer(frame),
                               SqlValue::of_integer(k)};
  params.push_back(exclude == "clip" ? SqlValue::of_text("clip")
                   : window >= 0     ? SqlValue::of_integer(window)
                                     : SqlValue::null_value());
  std::unique_ptr<LibraryDb> local;
  StatusOr<std::unique_ptr<LibrarySql>> db = open_library(args, false, true, &local);
  if (!db.ok()) return fail(db.status());
  MOTION_RETURN_IF_ERROR_CLI(library_require_table(**db, table));
  StatusOr<SqlRows> rows =
      (*db)->query("SELECT name, frame, distance FROM motion_nearest(?1, ?2, ?3, ?4, ?5) ORDER BY distance", params);
  if (!rows.ok()) return fail(rows.status());
  MOTION_RETURN_IF_ERROR_CLI(print_rows(*rows, args.has("--json")));
  return 0;
}

}  // namespace motion::cli
