// The library half of the main job (`motion demo`): the demo clips imported
// into a motion_library table, and the example queries of sql/examples run on it.
#include "demo_library.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "library_import.h"

namespace motion::cli {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Runs `sql` and prints its rows as an aligned table under `title`; returns the seconds it took.
StatusOr<double> print_query(LibraryDb& db, const std::string& title, const std::string& sql) {
  MOTION_ASSIGN_OR_RETURN(Statement st, db.prepare(sql));
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::vector<std::string>> rows;
  const int cols = sqlite3_column_count(st.get());
  std::vector<std::string> head;
  for (int c = 0; c < cols; ++c) head.push_back(sqlite3_column_name(st.get(), c));
  rows.push_back(head);
  int rc;
  while ((rc = sqlite3_step(st.get())) == SQLITE_ROW) {
    std::vector<std::string> row;
    for (int c = 0; c < cols; ++c) row.push_back(column_text(st.get(), c));
    rows.push_back(row);
  }
  if (rc != SQLITE_DONE) return db.error(title);
  const double s = seconds_since(t0);
  std::vector<std::size_t> width(static_cast<std::size_t>(cols), 0);
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < r.size(); ++c) width[c] = std::max(width[c], r[c].size());
  }
  std::printf("\n%s  (%.1f ms)\n", title.c_str(), 1000.0 * s);
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < r.size(); ++c) std::printf("  %-*s", static_cast<int>(width[c]), r[c].c_str());
    std::printf("\n");
  }
  return s;
}

}  // namespace

int demo_library(const std::string& dir, const std::vector<std::string>& bvh_files) {
  const std::string path = dir + "/library.db";
  std::error_code ec;
  std::filesystem::remove(path, ec);
  StatusOr<std::unique_ptr<LibraryDb>> db = LibraryDb::open(path, true, false);
  if (!db.ok()) return fail(db.status());
  std::vector<ImportFile> files;
  std::size_t xz_bytes = 0;
  for (const std::string& f : bvh_files) {
    files.push_back({f, std::filesystem::path(f).stem().string()});
    const auto xz = run_command("xz -9e -c " + shell_quote(f));
    if (xz.second < 0) return fail(Status(ErrorCode::kIo, "xz failed on " + f + " (bash scripts/setup installs it)"));
    xz_bytes += xz.first;
  }
  ImportSettings settings;
  settings.options.codec = CodecId::kFkbc;  // progressive: previews read only the coarse levels
  settings.jobs = 2;
  settings.progress = false;
  StatusOr<ImportSummary> sum = import_into(**db, files, settings);
  if (!sum.ok()) return fail(sum.status());
  if (sum->failed != 0) return fail(Status(ErrorCode::kIo, "the import of the demo clips failed"));
  const std::uintmax_t db_bytes = std::filesystem::file_size(path, ec);
  std::printf("\nlibrary %s: %zu clips imported (FKBC, max error 0.1 %% of the height) in %.2f s\n", path.c_str(),
              sum->imported, sum->seconds);
  std::printf("  BVH %zu bytes, xz -9e %zu bytes, streams %zu bytes (%.3f x xz), database file %ju bytes\n",
              sum->bvh_bytes, xz_bytes, sum->stream_bytes,
              static_cast<double>(sum->stream_bytes) / static_cast<double>(std::max<std::size_t>(xz_bytes, 1)),
              static_cast<std::uintmax_t>(db_bytes));
  const std::string t = kDefaultLibraryTable;
  LibraryDb& d = **db;
  struct Query {
    const char* title;
    std::string sql;
  };
  const std::vector<Query> queries = {
      {"clips, and the error each stream holds (its header's bound)",
       "SELECT name, frames, printf('%.2f s', frames * frame_time) AS duration, codec, bytes, "
       "printf('%.4f', json_extract(motion_info(motion), '$.max_error')) AS max_error FROM " +
           t + " ORDER BY name"},
      {"clips longer than 10 s",
       "SELECT name, printf('%.1f s', frames * frame_time) AS duration FROM " + t + " WHERE frames * frame_time > 10"},
      {"the right hand's path over the first second of each clip, from the stream",
       "SELECT l.name, j.name AS joint, count(*) AS frames, printf('%.1f .. %.1f', min(p.y), max(p.y)) AS height "
       "FROM " +
           t +
           " l, motion_joints(l.motion) j, motion_trajectory(l.motion, j.id, 0, "
           "min(l.frames, round(1 / l.frame_time)) - 1) p "
           "WHERE j.name IN ('Hand_R', 'RightHand') GROUP BY l.name, j.name ORDER BY l.name"},
      {"level-3 previews of every clip (1/8 of the frame rate, read from the coarse levels only)",
       "SELECT name, motion_frames(clip) AS frames, printf('%.3f', motion_frame_time(clip)) AS frame_time, "
       "length(clip) AS bytes, bytes AS full_bytes FROM " +
           t + " WHERE level = 3 ORDER BY name"},
      {"whole clips decoded to BVH, for comparison",
       "SELECT name, length(bvh) AS bvh_bytes FROM " + t + " ORDER BY name"},
      {"level-3 previews decoded to BVH",
       "SELECT name, length(bvh) AS bvh_bytes FROM " + t + " WHERE level = 3 ORDER BY name"},
  };
  std::vector<double> times;
  for (const Query& q : queries) {
    StatusOr<double> s = print_query(d, q.title, q.sql);
    if (!s.ok()) return fail(s.status());
    times.push_back(*s);
  }
  std::printf("\npreview timing: level-3 BVH of every clip %.1f ms, whole BVH %.1f ms (%.1f x faster)\n",
              1000.0 * times[5], 1000.0 * times[4], times[4] / std::max(times[5], 1e-9));
  return 0;
}

}  // namespace motion::cli
