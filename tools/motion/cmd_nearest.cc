// motion nearest DB CLIP FRAME [-k K] [--exclude clip|N] [--table T] [--json]
//
// The K frames of the library whose pose is nearest to frame FRAME of clip
// CLIP, through motion_nearest (docs/sql.md, docs/pose.md): a table of name,
// frame, distance (in skeleton heights) by default; --json an array of objects.
#include "library_db.h"
#include "query_output.h"

namespace motion::cli {

int run_nearest(const Args& args) {
  const std::string table = library_table(args);
  const std::string& path = args.positional[0];
  const std::string& clip = args.positional[1];
  int frame = 0;
  int k = 10;
  std::string error;
  Args frame_arg;
  frame_arg.options["FRAME"] = args.positional[2];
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
  StatusOr<std::unique_ptr<LibraryDb>> db = LibraryDb::open(path, false, true);
  if (!db.ok()) return fail(db.status());
  MOTION_RETURN_IF_ERROR_CLI((*db)->require_table(table));
  StatusOr<Statement> s =
      (*db)->prepare("SELECT name, frame, distance FROM motion_nearest(?1, ?2, ?3, ?4, ?5) ORDER BY distance");
  if (!s.ok()) return fail(s.status());
  sqlite3_bind_text(s->get(), 1, table.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s->get(), 2, clip.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(s->get(), 3, frame);
  sqlite3_bind_int(s->get(), 4, k);
  if (exclude == "clip") {
    sqlite3_bind_text(s->get(), 5, "clip", -1, SQLITE_STATIC);
  } else if (window >= 0) {
    sqlite3_bind_int(s->get(), 5, window);
  }
  MOTION_RETURN_IF_ERROR_CLI(print_rows((*db)->handle(), s->get(), args.has("--json"), path));
  return 0;
}

}  // namespace motion::cli
