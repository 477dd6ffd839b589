// motion import DB|--cluster HOST:PORT,... PATH... [the encode options, motion/encode_option_table.h] [--jobs N]
// [--table T]
#include <algorithm>
#include <cstdio>
#include <thread>

#include "library_import.h"
#include "motion/json_writer.h"

namespace motion::cli {

int run_import(const Args& args) {
  ImportSettings settings;
  settings.table = library_table(args);
  MOTION_RETURN_IF_ERROR_CLI(parse_encode_options(args, &settings.options));
  std::string error;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!parse_frame_option(args, "--jobs", cores, &settings.jobs, &error) || settings.jobs < 1) {
    return fail(Status(ErrorCode::kInvalidArgument, error.empty() ? "--jobs takes 1 or more" : error));
  }
  const std::vector<std::string> paths = library_operands(args);
  std::vector<std::string> missing;
  const std::vector<ImportFile> files = import_files(paths, &missing);
  for (const std::string& m : missing) std::fprintf(stderr, "motion: %s: no such file or folder\n", m.c_str());
  std::unique_ptr<LibraryDb> local;
  StatusOr<std::unique_ptr<LibrarySql>> sql = open_library(args, true, false, &local);
  if (!sql.ok()) return fail(sql.status());
  // A file: in WAL mode and checkpointed after (import_into of a LibraryDb); a cluster: as dqlite keeps it.
  StatusOr<ImportSummary> sum = local ? import_into(*local, files, settings) : import_into(**sql, files, settings);
  if (!sum.ok()) return fail(sum.status());
  const std::uint64_t db_bytes = (*sql)->bytes();
  JsonWriter j;
  j.begin_object();
  j.key("files").value(static_cast<std::int64_t>(sum->files + missing.size()));
  j.key("imported").value(static_cast<std::int64_t>(sum->imported));
  j.key("skipped").value(static_cast<std::int64_t>(sum->skipped));
  j.key("failed").value(static_cast<std::int64_t>(sum->failed + missing.size()));
  j.key("bvh_bytes").value(static_cast<std::int64_t>(sum->bvh_bytes));
  j.key("stream_bytes").value(static_cast<std::int64_t>(sum->stream_bytes));
  j.key("database_bytes").value(static_cast<std::int64_t>(db_bytes));
  j.key("seconds").value(sum->seconds);
  j.end_object();
  MOTION_RETURN_IF_ERROR_CLI(write_stdout(j.str() + "\n"));
  return sum->failed + missing.size() > 0 ? kExitFailure : 0;
}

}  // namespace motion::cli
