// motion import DB PATH... [the encode options, motion/encode_option_table.h] [--jobs N] [--table T]
#include <algorithm>
#include <cstdio>
#include <filesystem>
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
  std::vector<std::string> missing;
  const std::vector<ImportFile> files =
      import_files(std::vector<std::string>(args.positional.begin() + 1, args.positional.end()), &missing);
  for (const std::string& m : missing) std::fprintf(stderr, "motion: %s: no such file or folder\n", m.c_str());
  StatusOr<std::unique_ptr<LibraryDb>> db = LibraryDb::open(args.positional[0], true, false);
  if (!db.ok()) return fail(db.status());
  StatusOr<ImportSummary> sum = import_into(**db, files, settings);
  if (!sum.ok()) return fail(sum.status());
  std::error_code ec;
  const auto db_bytes = std::filesystem::file_size(args.positional[0], ec);
  JsonWriter j;
  j.begin_object();
  j.key("files").value(static_cast<std::int64_t>(sum->files + missing.size()));
  j.key("imported").value(static_cast<std::int64_t>(sum->imported));
  j.key("skipped").value(static_cast<std::int64_t>(sum->skipped));
  j.key("failed").value(static_cast<std::int64_t>(sum->failed + missing.size()));
  j.key("bvh_bytes").value(static_cast<std::int64_t>(sum->bvh_bytes));
  j.key("stream_bytes").value(static_cast<std::int64_t>(sum->stream_bytes));
  j.key("database_bytes").value(static_cast<std::int64_t>(ec ? 0 : db_bytes));
  j.key("seconds").value(sum->seconds);
  j.end_object();
  MOTION_RETURN_IF_ERROR_CLI(write_stdout(j.str() + "\n"));
  return sum->failed + missing.size() > 0 ? kExitFailure : 0;
}

}  // namespace motion::cli
