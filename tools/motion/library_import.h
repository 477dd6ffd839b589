// Encoding BVH files into a motion_library table: N encoder threads, one
// writer (this thread) committing in batches, skipping content already present.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "library_db.h"
#include "library_sql.h"
#include "motion/codec.h"

namespace motion::cli {

// A file to import and the clip name it gets: its path below the folder given
// on the command line without the extension ("run/dash_001"), or, for a file
// given itself, its name without the extension.
struct ImportFile {
  std::string path;
  std::string name;
};

// The .bvh files (any letter case) under `paths`, folders recursively, in
// sorted order per path. A path that does not exist is reported in `missing`.
std::vector<ImportFile> import_files(const std::vector<std::string>& paths, std::vector<std::string>* missing);

struct ImportSettings {
  std::string table = kDefaultLibraryTable;
  EncodeOptions options;
  int jobs = 1;
  bool progress = true;  // report on stderr (a bar on a terminal)
};

struct ImportSummary {
  std::size_t files = 0;
  std::size_t imported = 0;
  std::size_t skipped = 0;  // content already in the table (or twice in this run)
  std::size_t failed = 0;
  std::size_t bvh_bytes = 0;     // of the imported files
  std::size_t stream_bytes = 0;  // their streams
  double seconds = 0.0;
};

// The table's CREATE statement as import makes it: name, source (the file
// path) and the encode options of `o` for BVH inserted through SQL.
std::string create_library_sql(const std::string& table, const EncodeOptions& o);

// Imports `files`, creating the table when missing. Each bad file is reported
// on stderr ("motion: PATH:LINE:COL: ...") and counted in `failed`; the call
// fails only when the database itself fails (what was committed stays).
StatusOr<ImportSummary> import_into(LibraryDb& db, const std::vector<ImportFile>& files,
                                    const ImportSettings& settings);
// The same into a database file or a cluster (library_sql.h); on a cluster each clip is
// its own commit, and a lost leader is followed to the next (docs/cluster.md).
StatusOr<ImportSummary> import_into(LibrarySql& sql, const std::vector<ImportFile>& files,
                                    const ImportSettings& settings);

}  // namespace motion::cli
