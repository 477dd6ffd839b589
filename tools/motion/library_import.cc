#include "library_import.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>
#include <unordered_set>

#include "cli_interrupt.h"
#include "cli_progress.h"
#include "library_progress.h"
#include "motion/encode_options_json.h"
#include "shared/library_hash.h"

namespace motion::cli {
namespace {

namespace fs = std::filesystem;

// Commit after this many clips or stream bytes, whichever comes first.
constexpr std::size_t kBatchClips = 32;
constexpr std::size_t kBatchBytes = std::size_t{32} << 20;
// Encoders run at most this many files (per job) ahead of the writer.
constexpr std::size_t kWindowPerJob = 4;

bool is_bvh(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".bvh";
}

// What an encoder thread hands the writer for one file.
struct Outcome {
  bool ready = false;
  bool skipped = false;
  Status error;
  std::vector<std::uint8_t> stream;
  std::int64_t hash = 0;
  std::size_t bvh_bytes = 0;
};

// Files, results in file order, and the window that bounds memory.
class ImportQueue {
 public:
  ImportQueue(std::size_t files, std::size_t window) : results_(files), window_(window) {}

  // Blocks until file `i` may be encoded (it is within the window of the writer).
  void wait_for_room(std::size_t i) {
    std::unique_lock<std::mutex> lock(mutex_);
    room_.wait(lock, [&] { return i < written_ + window_; });
  }
  void put(std::size_t i, Outcome o) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      results_[i] = std::move(o);
      results_[i].ready = true;
    }
    ready_.notify_all();
  }
  // Blocks until file `i` (the next in order) is done, and takes its outcome.
  Outcome take(std::size_t i) {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait(lock, [&] { return results_[i].ready; });
    Outcome o = std::move(results_[i]);
    results_[i] = Outcome();
    written_ = i + 1;
    lock.unlock();
    room_.notify_all();
    return o;
  }
  // Lets every waiting encoder go (the writer stops early).
  void release() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      written_ = results_.size();
    }
    room_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::condition_variable room_;
  std::vector<Outcome> results_;
  std::size_t window_;
  std::size_t written_ = 0;
};

// Content hashes present in the table or claimed by an encoder in this run.
class HashSet {
 public:
  void add(std::int64_t h) { seen_.insert(h); }
  // True the first time `h` is seen; false when it is already present.
  bool claim(std::int64_t h) {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_.insert(h).second;
  }

 private:
  std::mutex mutex_;
  std::unordered_set<std::int64_t> seen_;
};

Outcome encode_file(const ImportFile& f, const EncodeOptions& options, HashSet* hashes) {
  Outcome o;
  StatusOr<std::string> text = read_file(f.path);
  if (!text.ok()) {
    o.error = text.status();
    return o;
  }
  o.bvh_bytes = text->size();
  o.hash = library::content_hash_sql(text->data(), text->size());
  if (!hashes->claim(o.hash)) {
    o.skipped = true;
    return o;
  }
  StatusOr<Clip> clip = parse_bvh(*text, f.path);
  if (!clip.ok()) {
    o.error = clip.status();
    return o;
  }
  if (std::optional<OptionError> e = check_encode_options(options, &*clip)) {
    o.error = at_path(f.path, flag_error(*e));
    return o;
  }
  StatusOr<std::vector<std::uint8_t>> stream = encode_clip(*clip, options);
  if (!stream.ok()) {
    o.error = at_path(f.path, stream.status());
    return o;
  }
  o.stream = std::move(stream).value();
  return o;
}

Status load_hashes(LibrarySql& sql, const std::string& table, HashSet* hashes) {
  MOTION_ASSIGN_OR_RETURN(SqlRows rows, sql.query("SELECT hash FROM " + sql_identifier(table)));
  for (const cluster::Row& r : rows.rows) hashes->add(r[0].integer);
  return Status();
}

// How often one clip's insert follows a new leader before the import gives up.
constexpr int kMaxFailovers = 5;

// The writer's side: inserts in file order, commits in batches (a file) or
// statement by statement (a cluster, where each commit is replicated).
class Writer {
 public:
  Writer(LibrarySql& sql, std::string table, bool with_source)
      : sql_(sql), table_(std::move(table)), with_source_(with_source) {}

  Status begin() { return sql_.batches() ? sql_.exec("BEGIN") : Status(); }
  // Inserts one clip; a refused row (a name already taken...) is returned as an error of that file only.
  // On a cluster, a lost leader is followed: the clip goes in again unless its hash shows the
  // first try was committed.
  Status insert(const ImportFile& f, const Outcome& o, bool* fatal) {
    std::vector<SqlValue> params = {SqlValue::of_text(f.name),
                                    SqlValue::of_blob(std::string(o.stream.begin(), o.stream.end())),
                                    SqlValue::of_integer(o.hash)};
    if (with_source_) params.push_back(SqlValue::of_text(f.path));
    const std::string sql = "INSERT INTO " + sql_identifier(table_) +
                            (with_source_ ? "(name, motion, hash, source) VALUES(?1, ?2, ?3, ?4)"
                                          : "(name, motion, hash) VALUES(?1, ?2, ?3)");
    Status error;
    for (int attempt = 0;; ++attempt) {
      error = sql_.exec(sql, params);
      if (error.ok()) break;
      if (attempt == kMaxFailovers) break;
      if (Status moved = sql_.failover(); !moved.ok()) {
        if (moved.code() != ErrorCode::kUnsupported)
          error = Status(error.code(), error.message() + "; " + moved.message());
        break;
      }
      StatusOr<SqlRows> present =
          sql_.query("SELECT 1 FROM " + sql_identifier(table_) + " WHERE hash = ?1", {SqlValue::of_integer(o.hash)});
      if (present.ok() && !present->rows.empty()) {
        error = Status();
        break;
      }
    }
    if (error.ok()) {
      pending_clips_ += 1;
      pending_bytes_ += o.stream.size();
      return Status();
    }
    // Errors such as SQLITE_FULL roll the whole transaction back: what this batch held is gone.
    // On a cluster the leader could not be reached again: the import stops.
    *fatal = sql_.batches() ? !sql_.in_transaction() : error.code() == ErrorCode::kIo;
    // "FILE: what" (the database's name, which starts the message, left out).
    std::string what = error.message();
    if (what.rfind(sql_.where() + ": ", 0) == 0) what = what.substr(sql_.where().size() + 2);
    return Status(error.code(), f.path + ": " + what);
  }
  Status maybe_commit(bool force) {
    if (!sql_.batches()) return Status();
    if (!force && pending_clips_ < kBatchClips && pending_bytes_ < kBatchBytes) return Status();
    MOTION_RETURN_IF_ERROR(sql_.exec("COMMIT"));
    pending_clips_ = 0;
    pending_bytes_ = 0;
    return force ? Status() : begin();
  }

 private:
  LibrarySql& sql_;
  std::string table_;
  bool with_source_;
  std::size_t pending_clips_ = 0;
  std::size_t pending_bytes_ = 0;
};

}  // namespace

std::vector<ImportFile> import_files(const std::vector<std::string>& paths, std::vector<std::string>* missing) {
  std::vector<ImportFile> out;
  for (const std::string& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<ImportFile> found;
      for (auto it = fs::recursive_directory_iterator(p, ec); !ec && it != fs::recursive_directory_iterator();
           it.increment(ec)) {
        if (!it->is_regular_file(ec) || !is_bvh(it->path())) continue;
        // Lexically: fs::relative would resolve a symbolic link and name the clip after its target.
        fs::path rel = it->path().lexically_relative(p).replace_extension();
        found.push_back({it->path().string(), rel.generic_string()});
      }
      std::sort(found.begin(), found.end(), [](const ImportFile& a, const ImportFile& b) { return a.path < b.path; });
      out.insert(out.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(p, ec)) {
      out.push_back({p, fs::path(p).stem().string()});
    } else {
      missing->push_back(p);
    }
  }
  return out;
}

std::string create_library_sql(const std::string& table, const EncodeOptions& o) {
  const std::string json = encode_options_json(o);
  std::string quoted;
  for (char c : json) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  return "CREATE VIRTUAL TABLE " + sql_identifier(table) + " USING motion_library(name TEXT, source TEXT, options='" +
         quoted + "')";
}

StatusOr<ImportSummary> import_into(LibraryDb& db, const std::vector<ImportFile>& files,
                                    const ImportSettings& settings) {
  // WAL (persistent in the file): readers go on while the library is written and never wait for a commit.
  MOTION_RETURN_IF_ERROR(db.exec("PRAGMA journal_mode=WAL"));
  LocalSql sql(db);
  StatusOr<ImportSummary> sum = import_into(sql, files, settings);
  // Copy the committed pages from the WAL into the file, so that its size is the library's. PASSIVE never
  // waits for readers; what it leaves (pages a reader still sees) the next checkpoint copies.
  if (sum.ok()) db.exec("PRAGMA wal_checkpoint(PASSIVE)");
  return sum;
}

StatusOr<ImportSummary> import_into(LibrarySql& db, const std::vector<ImportFile>& files,
                                    const ImportSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  MOTION_ASSIGN_OR_RETURN(const bool present, library_has_table(db, settings.table));
  if (!present) MOTION_RETURN_IF_ERROR(db.exec(create_library_sql(settings.table, settings.options)));
  MOTION_ASSIGN_OR_RETURN(std::vector<std::string> columns, library_columns(db, settings.table));
  const bool with_source = std::find(columns.begin(), columns.end(), "source") != columns.end();
  HashSet hashes;
  MOTION_RETURN_IF_ERROR(load_hashes(db, settings.table, &hashes));

  const std::size_t jobs = static_cast<std::size_t>(std::max(1, settings.jobs));
  ImportQueue queue(files.size(), jobs * kWindowPerJob);
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> workers;
  for (std::size_t w = 0; w < std::min(jobs, files.size()); ++w) {
    workers.emplace_back([&] {
      const InterruptScope interruptible;  // Ctrl-C stops an encode mid-file
      for (std::size_t i; (i = next.fetch_add(1)) < files.size();) {
        queue.wait_for_room(i);
        queue.put(i, encode_file(files[i], settings.options, &hashes));
      }
    });
  }

  ImportSummary sum;
  sum.files = files.size();
  ImportProgress progress(files.size(), show_progress());
  Writer writer(db, settings.table, with_source);
  Status fatal_error = writer.begin();
  std::size_t bvh_read = 0;
  for (std::size_t i = 0; i < files.size() && fatal_error.ok(); ++i) {
    Outcome o = queue.take(i);
    bvh_read += o.bvh_bytes;
    Status error = o.error;
    if (error.code() == ErrorCode::kInterrupted || interrupted()) {
      // Keep what is finished: commit the clips inserted so far; a rerun skips them (content hashes).
      fatal_error = writer.maybe_commit(true);
      if (fatal_error.ok()) {
        fatal_error = Status(
            ErrorCode::kInterrupted,
            "interrupted after " + std::to_string(sum.imported + sum.skipped) + " of " + std::to_string(files.size()) +
                " files; the clips imported so far are stored, and the same import goes on from there");
      }
      break;
    }
    if (error.ok() && o.skipped) {
      sum.skipped += 1;
    } else if (error.ok()) {
      bool fatal = false;
      error = writer.insert(files[i], o, &fatal);
      if (error.ok()) {
        sum.imported += 1;
        sum.bvh_bytes += o.bvh_bytes;
        sum.stream_bytes += o.stream.size();
        fatal_error = writer.maybe_commit(false);
      } else if (fatal) {
        fatal_error =
            Status(error.code(), error.message() + (db.batches() ? " (the clips since the last commit were not stored)"
                                                                 : " (the clips before it are stored; the "
                                                                   "same import goes on from there)"));
        error = Status();
      }
    }
    if (!error.ok()) {
      sum.failed += 1;
      if (settings.progress) {
        progress.message("motion: " + error.message());
      } else {
        std::fprintf(stderr, "motion: %s\n", error.message().c_str());
      }
    }
    if (settings.progress) progress.update(i + 1, bvh_read, sum.bvh_bytes, sum.stream_bytes);
  }
  queue.release();
  for (std::thread& w : workers) w.join();
  if (fatal_error.ok()) fatal_error = writer.maybe_commit(true);
  if (settings.progress) progress.finish();
  if (!fatal_error.ok()) {
    if (db.in_transaction()) db.exec("ROLLBACK");
    return fatal_error;
  }
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace motion::cli
