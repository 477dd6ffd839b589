// A counting VFS: wraps the default SQLite VFS and counts the bytes read from
// main database files (xRead), for the library benchmark and tests.
//
//   motion::cli::register_counting_vfs();
//   sqlite3_open_v2(path, &db, SQLITE_OPEN_READONLY, motion::cli::kCountingVfs);
//   motion::cli::reset_read_counts();  ...  motion::cli::read_bytes();
#pragma once

#include <cstdint>

namespace motion::cli {

inline constexpr const char* kCountingVfs = "motion-counting";

// Registers the VFS (once; later calls do nothing). Returns an SQLite code.
int register_counting_vfs();
// Bytes and xRead calls on main database files since the last reset.
std::uint64_t read_bytes();
std::uint64_t read_calls();
void reset_read_counts();

}  // namespace motion::cli
