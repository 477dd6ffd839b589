// motion bench library PATH... [--codec C] [--max-errors E] [--layers Q]
//
// Builds a library table from the BVH files (lossless, or max-error E) in a
// temporary database, then measures through a counting VFS, each query on a
// fresh connection (a cold page cache), the bytes read from the database file
// and the time of: (a) a level-3 preview of every clip, (b) frames 100-199 of
// the longest clip, (c) one end effector's trajectory over that clip; each
// against reading (and decoding) the clips whole; with --layers Q > 1 also (a)
// at quality layer 0. CSV on stdout.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "library_counting_vfs.h"
#include "library_import.h"
#include "library_schema.h"

namespace motion::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct Measure {
  std::uint64_t bytes = 0;  // read from the database file while the query ran
  double seconds = 0.0;
  std::int64_t rows = 0;
  std::int64_t result_bytes = 0;  // sum of length(result) (or of the decoded clips' values)
};

// Runs `sql` (text parameters `params`) on a fresh connection through the
// counting VFS; when `decode` is set, decodes each row's BLOB (column 0) with
// decode_stream. `warm_up`, when given, runs first on the same connection
// (uncounted), so that the b-trees' upper pages are in the page cache.
StatusOr<Measure> measure(const std::string& db_path, const std::string& sql, const std::vector<std::string>& params,
                          bool decode = false, const std::string& warm_up = "") {
  MOTION_ASSIGN_OR_RETURN(std::unique_ptr<LibraryDb> db, LibraryDb::open(db_path, false, true, kCountingVfs));
  if (!warm_up.empty()) MOTION_RETURN_IF_ERROR(db->exec("BEGIN; " + warm_up));
  MOTION_ASSIGN_OR_RETURN(Statement s, db->prepare(sql));
  for (std::size_t i = 0; i < params.size(); ++i) {
    sqlite3_bind_text(s.get(), static_cast<int>(i + 1), params[i].c_str(), -1, SQLITE_TRANSIENT);
  }
  Measure m;
  reset_read_counts();
  const Clock::time_point t0 = Clock::now();
  int rc;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
    m.rows += 1;
    if (decode) {
      const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.get(), 0));
      StatusOr<Clip> clip = decode_stream(data, static_cast<std::size_t>(sqlite3_column_bytes(s.get(), 0)));
      if (!clip.ok()) return clip.status();
      m.result_bytes += static_cast<std::int64_t>(clip->values.size() * sizeof(double));
    } else {
      m.result_bytes += sqlite3_column_int64(s.get(), 0);
    }
  }
  m.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  m.bytes = read_bytes();
  if (rc != SQLITE_DONE) return db->error("running '" + sql + "'");
  return m;
}

std::string sql_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

void row(const char* name, const Measure& m, const Measure& whole) {
  std::printf("%s,%lld,%llu,%.6f,%llu,%.6f,%.4f,%.2f\n", name, static_cast<long long>(m.rows),
              static_cast<unsigned long long>(m.bytes), m.seconds, static_cast<unsigned long long>(whole.bytes),
              whole.seconds, whole.bytes ? static_cast<double>(m.bytes) / static_cast<double>(whole.bytes) : 0.0,
              m.seconds > 0 ? whole.seconds / m.seconds : 0.0);
}

// The header and chunk bytes a decode of frames [from, to] at `level` needs, and their pages.
struct Covering {
  std::size_t bytes = 0;
  std::string joint;                 // the first end effector's tip (trajectory_reads)
  std::size_t trajectory_bytes = 0;  // header + what a whole-clip trajectory of `joint` reads
  bool heads_only = false;           // ... the chunk heads alone
  std::string keys;                  // the <table>_chunk keys of the range's rows, comma-separated
  std::int64_t model = 0;            // the <table>_model row its header row refers to (0: none)
};

StatusOr<Covering> covering(const std::string& db_path, const std::string& table, const std::string& clip, int level,
                            int from, int to) {
  MOTION_ASSIGN_OR_RETURN(std::unique_ptr<LibraryDb> db, LibraryDb::open(db_path, false, true));
  MOTION_ASSIGN_OR_RETURN(Statement s, db->prepare("SELECT motion FROM " + sql_identifier(table) + " WHERE name = ?1"));
  sqlite3_bind_text(s.get(), 1, clip.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(s.get()) != SQLITE_ROW) return db->error("reading " + clip);
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.get(), 0));
  MOTION_ASSIGN_OR_RETURN(StreamInfo info,
                          read_stream_info(data, static_cast<std::size_t>(sqlite3_column_bytes(s.get(), 0))));
  MOTION_ASSIGN_OR_RETURN(Statement id, db->prepare("SELECT rowid FROM " + sql_identifier(table) + " WHERE name = ?1"));
  sqlite3_bind_text(id.get(), 1, clip.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(id.get()) != SQLITE_ROW) return db->error("reading the rowid of " + clip);
  const std::int64_t rowid = sqlite3_column_int64(id.get(), 0);
  Covering c;
  // A table with shared skeletons (docs/library.md): its header row starts with the u32 id of its model row.
  MOTION_ASSIGN_OR_RETURN(Statement shared, db->prepare("SELECT count(*) FROM sqlite_schema WHERE name = ?1"));
  const std::string model_table = table + "_model";
  sqlite3_bind_text(shared.get(), 1, model_table.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(shared.get()) == SQLITE_ROW && sqlite3_column_int(shared.get(), 0) > 0) {
    MOTION_ASSIGN_OR_RETURN(Statement row, db->prepare("SELECT substr(data, 1, 4) FROM " +
                                                       sql_identifier(table + "_chunk") + " WHERE id = ?1"));
    sqlite3_bind_int64(row.get(), 1, sql::library::header_key(rowid));
    if (sqlite3_step(row.get()) == SQLITE_ROW && sqlite3_column_bytes(row.get(), 0) == 4) {
      const auto* b = static_cast<const std::uint8_t*>(sqlite3_column_blob(row.get(), 0));
      for (int k = 0; k < 4; ++k) c.model |= std::int64_t{b[k]} << (8 * k);
    }
  }
  c.bytes = info.header_bytes;
  c.keys = std::to_string(sql::library::header_key(rowid));
  for (int i : needed_chunks(info, level, from, to)) {
    c.bytes += info.chunks[static_cast<std::size_t>(i)].size;
    c.keys += "," + std::to_string(sql::library::chunk_key(rowid, info.chunks[static_cast<std::size_t>(i)].level, i)) +
              "," + std::to_string(sql::library::head_key(rowid, i));
  }
  const std::vector<int> ends = info.skeleton.end_effectors();
  if (ends.empty()) return c;
  // The end effector's first End Site with a non-zero OFFSET (IKBP's tip), else the end effector.
  int node = ends[0];
  for (int k = 0; k < info.skeleton.node_count(); ++k) {
    const Node& n = info.skeleton.nodes[static_cast<std::size_t>(k)];
    if (n.parent == ends[0] && n.is_end_site && n.offset.norm() > 0) {
      node = k;
      break;
    }
  }
  c.joint = info.skeleton.nodes[static_cast<std::size_t>(node)].name;
  const std::size_t size = static_cast<std::size_t>(sqlite3_column_bytes(s.get(), 0));
  MOTION_ASSIGN_OR_RETURN(TrajectoryReads reads, trajectory_reads(data, size, node, 0, info.frames - 1));
  MOTION_ASSIGN_OR_RETURN(std::vector<std::size_t> heads, chunk_head_sizes(data, size));
  c.trajectory_bytes = info.header_bytes;
  c.heads_only = reads.heads_only;
  for (int i : reads.chunks) {
    c.trajectory_bytes +=
        reads.heads_only ? heads[static_cast<std::size_t>(i)] : info.chunks[static_cast<std::size_t>(i)].size;
  }
  return c;
}

}  // namespace

int bench_library(const Args& args, const std::vector<std::string>& paths) {
  if (register_counting_vfs() != SQLITE_OK) return fail(Status(ErrorCode::kIo, "cannot register the counting VFS"));
  std::vector<ImportFile> files;
  for (const std::string& p : paths) files.push_back({p, std::filesystem::path(p).stem().string()});
  ImportSettings settings;
  settings.progress = false;
  settings.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::string codec = args.get("--codec", "ikbp");
  if (!parse_codec_name(codec.substr(0, codec.find(',')), &settings.options.codec)) {
    return fail(Status(ErrorCode::kInvalidArgument, "unknown codec '" + codec + "'"));
  }
  settings.options.mode = CodingMode::kLossless;
  if (args.has("--layers")) settings.options.layers = std::stoi(args.get("--layers"));  // checked: 1 or more
  if (args.has("--max-errors")) {
    std::string error;
    settings.options.mode = CodingMode::kMaxError;
    Args first;
    first.options["--max-error"] = args.get("--max-errors").substr(0, args.get("--max-errors").find(','));
    if (!parse_number_option(first, "--max-error", &settings.options.max_error, &error)) {
      return fail(Status(ErrorCode::kInvalidArgument, error));
    }
  }
  const std::string db_path =
      (std::filesystem::temp_directory_path() / ("motion-bench-library-" + std::to_string(getpid()) + ".db")).string();
  std::filesystem::remove(db_path);
  StatusOr<ImportSummary> sum = [&]() -> StatusOr<ImportSummary> {
    MOTION_ASSIGN_OR_RETURN(std::unique_ptr<LibraryDb> db, LibraryDb::open(db_path, true, false));
    return import_into(*db, files, settings);
  }();
  if (!sum.ok()) return fail(sum.status());
  const std::string table = sql_identifier(settings.table);
  std::printf(
      "# import: %zu clips (%zu failed), %d jobs, %s %s, %.3f s, BVH %zu bytes, streams %zu bytes, database %llu "
      "bytes\n",
      sum->imported, sum->failed, settings.jobs, codec_name(settings.options.codec), mode_name(settings.options.mode),
      sum->seconds, sum->bvh_bytes, sum->stream_bytes,
      static_cast<unsigned long long>(std::filesystem::file_size(db_path)));

  auto run = [&](const std::string& sql, const std::vector<std::string>& params, bool decode = false,
                 const std::string& warm_up = "") {
    StatusOr<Measure> m = measure(db_path, sql, params, decode, warm_up);
    if (!m.ok()) std::fprintf(stderr, "motion: %s\n", m.status().message().c_str());
    return m.ok() ? *m : Measure();
  };
  StatusOr<std::unique_ptr<LibraryDb>> db = LibraryDb::open(db_path, false, true);
  if (!db.ok()) return fail(db.status());
  StatusOr<Statement> longest = (*db)->prepare("SELECT name, frames FROM " + table + " ORDER BY frames DESC LIMIT 1");
  if (!longest.ok() || sqlite3_step(longest->get()) != SQLITE_ROW)
    return fail(Status(ErrorCode::kIo, "no clip imported"));
  const std::string clip = column_text(longest->get(), 0);
  const int frames = sqlite3_column_int(longest->get(), 1);
  longest->reset();  // finalize
  const int from = std::min(100, frames - 1);
  const int to = std::min(199, frames - 1);

  std::size_t level3_needed = 0;
  std::size_t level3_layer0_needed = 0;
  {
    StatusOr<Statement> all = (*db)->prepare("SELECT motion FROM " + table);
    if (!all.ok()) return fail(all.status());
    while (sqlite3_step(all->get()) == SQLITE_ROW) {
      const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(all->get(), 0));
      StatusOr<StreamInfo> info = read_stream_info(data, static_cast<std::size_t>(sqlite3_column_bytes(all->get(), 0)));
      if (!info.ok()) return fail(info.status());
      level3_needed += info->level_bytes[static_cast<std::size_t>(std::min(3, info->levels))];
      level3_layer0_needed += info->layer_bytes[static_cast<std::size_t>(std::min(3, info->levels))][0];
    }
  }
  std::printf("# level 3 of every clip needs %zu stream bytes (header + chunks of level >= 3)\n", level3_needed);
  if (settings.options.layers > 1) {
    std::printf("# level 3 layer 0 of every clip needs %zu stream bytes (header + chunks of level >= 3, layer 0)\n",
                level3_layer0_needed);
  }
  std::printf("query,rows,bytes_read,seconds,whole_bytes_read,whole_seconds,bytes_ratio,speedup\n");
  const Measure all = run("SELECT length(motion) FROM " + table, {});
  const Measure all_decoded = run("SELECT motion FROM " + table, {}, true);
  const Measure all_bvh = run("SELECT length(bvh) FROM " + table, {});
  row("whole_library_read", all, all);
  row("whole_library_decode", all_decoded, all);
  row("a_preview_level3_stream", run("SELECT length(clip) FROM " + table + " WHERE level = 3", {}), all_decoded);
  row("a_preview_level3_bvh", run("SELECT length(bvh) FROM " + table + " WHERE level = 3", {}), all_bvh);
  if (settings.options.layers > 1) {
    row("a_preview_level3_layer0_stream",
        run("SELECT length(clip) FROM " + table + " WHERE level = 3 AND layer = 0", {}), all_decoded);
  }
  const Measure one = run("SELECT length(motion) FROM " + table + " WHERE name = ?1", {clip});
  row("b_range_100_199_stream",
      run("SELECT length(clip) FROM " + table + " WHERE name = ?1 AND from_frame = " + std::to_string(from) +
              " AND to_frame = " + std::to_string(to),
          {clip}),
      one);
  row("b_range_100_199_bvh",
      run("SELECT length(bvh) FROM " + table + " WHERE name = ?1 AND from_frame = " + std::to_string(from) +
              " AND to_frame = " + std::to_string(to),
          {clip}),
      one);
  // The same with the upper b-tree pages cached: another clip's frames read first in the same transaction.
  const std::string warm = "SELECT length(clip) FROM " + table + " WHERE name = (SELECT name FROM " + table +
                           " WHERE name <> " + sql_quote(clip) +
                           " ORDER BY frames LIMIT 1) AND from_frame = 0 AND to_frame = 0";
  row("b_range_100_199_stream_warm",
      run("SELECT length(clip) FROM " + table + " WHERE name = ?1 AND from_frame = " + std::to_string(from) +
              " AND to_frame = " + std::to_string(to),
          {clip}, false, warm),
      one);
  StatusOr<Covering> cover = covering(db_path, settings.table, clip, 0, from, to);
  if (!cover.ok()) return fail(cover.status());
  // The floor for (b): exactly the rows that range needs (the header's, its
  // shared skeleton's and the covering chunks', with their heads), read straight from the shadow table
  // after the same warm-up; the library's read minus this is its overhead.
  row("b_range_100_199_rows_alone_warm",
      run("SELECT length(data || x'') FROM " + sql_identifier(settings.table + "_chunk") + " WHERE id IN (" +
              cover->keys + ")" +
              (cover->model
                   ? " UNION ALL SELECT length(data || x'') FROM " + sql_identifier(settings.table + "_model") +
                         " WHERE id = " + std::to_string(cover->model)
                   : std::string()),
          {}, false, warm),
      one);
  row("c_trajectory",
      run("SELECT length(trajectory) FROM " + table + " WHERE name = ?1 AND joint = ?2", {clip, cover->joint}), one);
  StatusOr<Statement> page = (*db)->prepare("PRAGMA page_size");
  const int page_size = page.ok() && sqlite3_step(page->get()) == SQLITE_ROW ? sqlite3_column_int(page->get(), 0) : 0;
  std::printf(
      "# longest clip %s (%d frames); frames %d-%d: header + covering chunks %zu bytes, page %d bytes; "
      "trajectory of %s: header + %s %zu bytes\n",
      clip.c_str(), frames, from, to, cover->bytes, page_size, cover->joint.c_str(),
      cover->heads_only ? "chunk heads" : "chunks", cover->trajectory_bytes);
  page->reset();
  db->reset();  // close before removing the file
  if (!std::getenv("MOTION_BENCH_KEEP")) {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db_path + suffix);
  }
  return 0;
}

}  // namespace motion::cli
