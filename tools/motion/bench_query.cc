// motion bench query PATH...
//
// Content queries over a large library (docs/results.md, "Content queries"):
// encodes each BVH file once (the default bound), inserts the streams under
// as many names as make >= 3,000 clips into bench_query.db in the current
// directory (run it from build/), once into a table with the spatial index
// and the pose features and once into one without (their tables dropped), and reports the
// insert times, the index's bytes against the streams' (dbstat), and, warm
// (best of 3 after one run), the time and bytes read (counting VFS; also of
// the first run, from an empty page cache) of a
// selective query (about 0.5 % of the frames), an unselective one and a
// self-join through motion_search against the brute-force queries through
// motion_trajectory, after checking that each gives identical rows.
#include "bench_query.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "library_counting_vfs.h"
#include "library_db.h"
#include "motion/bvh.h"
#include "motion/codec.h"

namespace motion::cli {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kMinClips = 3000;

struct Run {
  double seconds = 0;
  double cpu_seconds = 0;  // of this process (std::clock), steadier than wall time on a loaded machine
  std::uint64_t bytes = 0;
  std::uint64_t cold_bytes = 0;  // of the first run, after the page cache was emptied
  std::vector<std::string> rows;
};

// `sql` on `db`: best of 3 after one warm-up run (which starts from an empty
// page cache: its bytes are the cold figure); rows as text.
StatusOr<Run> timed(LibraryDb& db, const std::string& sql) {
  Run best;
  std::uint64_t cold = 0;
  for (int i = 0; i < 4; ++i) {
    if (i == 0) MOTION_RETURN_IF_ERROR(db.exec("PRAGMA shrink_memory"));
    MOTION_ASSIGN_OR_RETURN(auto s, db.prepare(sql));
    Run r;
    reset_read_counts();
    const Clock::time_point t0 = Clock::now();
    const std::clock_t c0 = std::clock();
    int rc;
    while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
      std::string line;
      for (int c = 0; c < sqlite3_column_count(s.get()); ++c) {
        const unsigned char* v = sqlite3_column_text(s.get(), c);
        line += (v ? reinterpret_cast<const char*>(v) : "NULL") + std::string("|");
      }
      r.rows.push_back(std::move(line));
    }
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    r.cpu_seconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    r.bytes = read_bytes();
    if (rc != SQLITE_DONE) return db.error("running '" + sql + "'");
    if (i == 0) cold = r.bytes;
    if (i == 1 || (i > 1 && r.seconds < best.seconds)) best = std::move(r);
  }
  best.cold_bytes = cold;
  return best;
}

StatusOr<double> insert_all(LibraryDb& db, const std::string& table,
                            const std::vector<std::vector<std::uint8_t>>& streams, int copies) {
  const Clock::time_point t0 = Clock::now();
  MOTION_RETURN_IF_ERROR(db.exec("BEGIN"));
  MOTION_ASSIGN_OR_RETURN(auto s, db.prepare("INSERT INTO " + table + "(name, motion) VALUES(?1, ?2)"));
  for (int c = 0; c < copies; ++c) {
    for (std::size_t i = 0; i < streams.size(); ++i) {
      const std::string name = "clip" + std::to_string(i) + "_" + std::to_string(c);
      sqlite3_reset(s.get());
      sqlite3_bind_text(s.get(), 1, name.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_blob64(s.get(), 2, streams[i].data(), streams[i].size(), SQLITE_STATIC);
      if (sqlite3_step(s.get()) != SQLITE_DONE) return db.error("inserting " + name);
    }
  }
  MOTION_RETURN_IF_ERROR(db.exec("COMMIT"));
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

StatusOr<std::string> one(LibraryDb& db, const std::string& sql) {
  MOTION_ASSIGN_OR_RETURN(auto s, db.prepare(sql));
  if (sqlite3_step(s.get()) != SQLITE_ROW) return db.error("running '" + sql + "'");
  const unsigned char* v = sqlite3_column_text(s.get(), 0);
  return std::string(v ? reinterpret_cast<const char*>(v) : "NULL");
}

Status compare(LibraryDb& db, const char* what, const std::string& fast_sql, const std::string& brute_sql) {
  MOTION_ASSIGN_OR_RETURN(Run fast, timed(db, fast_sql));
  MOTION_ASSIGN_OR_RETURN(Run brute, timed(db, brute_sql));
  if (fast.rows != brute.rows) {
    return Status(ErrorCode::kCorrupt, std::string(what) + ": motion_search gives " + std::to_string(fast.rows.size()) +
                                           " rows, the brute-force query " + std::to_string(brute.rows.size()) +
                                           " (or other rows)");
  }
  std::printf("%s,%zu,%.6f,%.6f,%llu,%llu,%.6f,%.6f,%llu,%llu,%.1f\n", what, fast.rows.size(), fast.seconds,
              fast.cpu_seconds, static_cast<unsigned long long>(fast.bytes),
              static_cast<unsigned long long>(fast.cold_bytes), brute.seconds, brute.cpu_seconds,
              static_cast<unsigned long long>(brute.bytes), static_cast<unsigned long long>(brute.cold_bytes),
              fast.seconds > 0 ? brute.seconds / fast.seconds : 0.0);
  return Status();
}

// motion_nearest on the library: warm (the connection's features cached), after a
// write (the features read again from lib_pose), and, after lib_pose is dropped,
// the brute force a table without it answers by (every stream decoded); the
// rows must be identical.
Status bench_nearest(LibraryDb& db) {
  MOTION_ASSIGN_OR_RETURN(const std::string query, one(db, "SELECT name FROM lib ORDER BY rowid LIMIT 1"));
  const std::string sql =
      "SELECT name, frame, printf('%.17g', distance) FROM motion_nearest('lib', '" + query + "', 40, 10)";
  MOTION_ASSIGN_OR_RETURN(const std::string pose_bytes, one(db, "SELECT sum(length(data)) FROM lib_pose"));
  MOTION_ASSIGN_OR_RETURN(const std::string pose_table_bytes,
                          one(db, "SELECT sum(pgsize) FROM dbstat WHERE name = 'lib_pose'"));
  std::printf("pose_bytes,%s\npose_table_bytes,%s\n", pose_bytes.c_str(), pose_table_bytes.c_str());
  MOTION_ASSIGN_OR_RETURN(Run warm, timed(db, sql));
  // A write invalidates the cache: the next call reads lib_pose again.
  double reload = 1e300;
  for (int i = 0; i < 3; ++i) {
    MOTION_RETURN_IF_ERROR(db.exec("UPDATE lib SET name = name WHERE rowid = 1"));
    const Clock::time_point t0 = Clock::now();
    MOTION_ASSIGN_OR_RETURN(const std::string first, one(db, sql));
    reload = std::min(reload, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  MOTION_RETURN_IF_ERROR(db.exec("DROP TABLE lib_pose"));
  const Clock::time_point t0 = Clock::now();
  MOTION_ASSIGN_OR_RETURN(auto s, db.prepare(sql));
  std::vector<std::string> brute;
  while (sqlite3_step(s.get()) == SQLITE_ROW) {
    std::string line;
    for (int c = 0; c < 3; ++c)
      line += std::string(reinterpret_cast<const char*>(sqlite3_column_text(s.get(), c))) + "|";
    brute.push_back(std::move(line));
  }
  const double brute_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (brute != warm.rows) {
    return Status(ErrorCode::kCorrupt,
                  "motion_nearest: the features from lib_pose and from the streams give other rows");
  }
  std::printf("nearest,rows,warm_s,after_write_s,streams_s\nnearest top-10,%zu,%.6f,%.6f,%.3f\n", warm.rows.size(),
              warm.seconds, reload, brute_s);
  return Status();
}

Status run(const std::vector<std::string>& files) {
  std::vector<std::vector<std::uint8_t>> streams;
  double encode_seconds = 0;
  for (const std::string& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    MOTION_ASSIGN_OR_RETURN(Clip clip, parse_bvh(text, f));
    const Clock::time_point t0 = Clock::now();
    MOTION_ASSIGN_OR_RETURN(std::vector<std::uint8_t> s, encode_clip(clip, EncodeOptions()));
    encode_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    streams.push_back(std::move(s));
  }
  if (streams.empty()) return Status(ErrorCode::kInvalidArgument, "bench query needs BVH files");
  const int copies = static_cast<int>((kMinClips + streams.size() - 1) / streams.size());
  const std::string path = "bench_query.db";
  for (const char* suffix : {"", "-journal", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
  MOTION_RETURN_IF_ERROR(register_counting_vfs() == SQLITE_OK ? Status()
                                                              : Status(ErrorCode::kIo, "cannot register the VFS"));
  MOTION_ASSIGN_OR_RETURN(std::unique_ptr<LibraryDb> db, LibraryDb::open(path, true, false, kCountingVfs));
  MOTION_RETURN_IF_ERROR(
      db->exec("CREATE VIRTUAL TABLE lib USING motion_library(name TEXT);"
               "CREATE VIRTUAL TABLE plain USING motion_library(name TEXT);"
               "DROP TABLE plain_bbox; DROP TABLE plain_boxclip; DROP TABLE plain_skeleton; DROP TABLE plain_pose;"));
  MOTION_ASSIGN_OR_RETURN(const double plain_s, insert_all(*db, "plain", streams, copies));
  MOTION_ASSIGN_OR_RETURN(const double indexed_s, insert_all(*db, "lib", streams, copies));
  MOTION_RETURN_IF_ERROR(db->exec("DROP TABLE plain"));
  MOTION_ASSIGN_OR_RETURN(const std::string clips, one(*db, "SELECT count(*) FROM lib"));
  MOTION_ASSIGN_OR_RETURN(const std::string frames, one(*db, "SELECT sum(frames) FROM lib"));
  MOTION_ASSIGN_OR_RETURN(const std::string stream_bytes, one(*db, "SELECT sum(bytes) FROM lib"));
  MOTION_ASSIGN_OR_RETURN(const std::string index_bytes,
                          one(*db,
                              "SELECT sum(pgsize) FROM dbstat WHERE name LIKE 'lib_bbox%' OR name IN "
                              "('lib_boxclip', 'lib_skeleton')"));
  MOTION_ASSIGN_OR_RETURN(const std::string chunk_bytes,
                          one(*db, "SELECT sum(pgsize) FROM dbstat WHERE name IN ('lib_chunk', 'lib_clip')"));
  MOTION_ASSIGN_OR_RETURN(const std::string boxes, one(*db, "SELECT count(*) FROM lib_bbox"));
  std::printf("clips,%s\nframes,%s\nboxes,%s\nstream_bytes,%s\nstream_table_bytes,%s\nindex_bytes,%s\n", clips.c_str(),
              frames.c_str(), boxes.c_str(), stream_bytes.c_str(), chunk_bytes.c_str(), index_bytes.c_str());
  std::printf("encode_seconds_once,%.3f\ninsert_seconds_without_index,%.3f\ninsert_seconds_with_index,%.3f\n",
              encode_seconds, plain_s, indexed_s);
  // A threshold that about 0.5 % of the frames pass.
  const std::string joint = "'Hand_R'";
  const long long n = std::stoll(frames);
  MOTION_ASSIGN_OR_RETURN(const std::string y,
                          one(*db, "SELECT printf('%.17g', t.y) FROM lib, motion_trajectory(lib.motion, " + joint +
                                       ") t ORDER BY t.y DESC LIMIT 1 OFFSET " + std::to_string(n / 200)));
  std::printf(
      "query,rows,search_s,search_cpu_s,search_bytes,search_cold_bytes,brute_s,brute_cpu_s,brute_bytes,brute_cold_"
      "bytes,"
      "speedup\n");
  const std::string cols = "printf('%.17g %.17g %.17g', x, y, z)";
  MOTION_RETURN_IF_ERROR(compare(*db, "selective (y > T)",
                                 "SELECT name, frame, " + cols + " FROM motion_search('lib', " + joint +
                                     ") WHERE y > " + y + " ORDER BY name, frame",
                                 "SELECT lib.name, t.frame, printf('%.17g %.17g %.17g', t.x, t.y, t.z) FROM lib, "
                                 "motion_trajectory(lib.motion, " +
                                     joint + ") t WHERE t.y > " + y + " ORDER BY 1, 2"));
  MOTION_RETURN_IF_ERROR(compare(
      *db, "unselective (y > -1e9)", "SELECT count(*), sum(y) FROM motion_search('lib', " + joint + ") WHERE y > -1e9",
      "SELECT count(*), sum(t.y) FROM lib, motion_trajectory(lib.motion, " + joint + ") t WHERE t.y > -1e9"));
  MOTION_RETURN_IF_ERROR(compare(*db, "self-join (hand above head; y > T)",
                                 "SELECT a.name, a.frame FROM motion_search('lib', " + joint +
                                     ") a JOIN motion_search('lib', 'Head') b ON b.name = a.name AND b.frame = "
                                     "a.frame WHERE a.y > " +
                                     y + " AND a.y > b.y ORDER BY 1, 2",
                                 "SELECT lib.name, a.frame FROM lib, motion_trajectory(lib.motion, " + joint +
                                     ") a, motion_trajectory(lib.motion, 'Head') b WHERE b.frame = a.frame AND a.y > " +
                                     y + " AND a.y > b.y ORDER BY 1, 2"));
  MOTION_RETURN_IF_ERROR(bench_nearest(*db));
  return Status();
}

}  // namespace

int bench_query(const Args&, const std::vector<std::string>& files) {
  const Status s = run(files);
  if (!s.ok()) {
    std::fprintf(stderr, "motion: bench query: %s\n", s.message().c_str());
    return 1;
  }
  return 0;
}

}  // namespace motion::cli
