// Reading and writing the motion_library shadow tables (docs/library.md):
// a clip's stream lives in <table>_chunk as one row for the header and one
// row per chunk, so that a decode fetches only the rows it needs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "library_binding.h"
#include "library_models.h"
#include "motion/codec.h"
#include "shadow_statements.h"
#include "sql_support.h"

namespace motion::sql::library {

// A stream as far as it was read: `bytes` has the full stream's size, holding
// the header and the chunks listed in `present` at their offsets (zeros
// elsewhere); enough for the codec's decoders given the same chunks (needed_chunks).
struct PartialStream {
  std::vector<std::uint8_t> bytes;
  StreamInfo info;
  std::size_t bytes_read = 0;  // header + chunk bytes fetched from the table
  ClipBinding binding;         // the clip row the rows were checked against (library_binding.h)
};

// Every chunk of a stream: 0 .. info.chunks.size() - 1.
std::vector<int> all_chunks(const StreamInfo& info);

// The statements of one table, prepared on first use and kept until close().
class ClipStore {
 public:
  ClipStore(sqlite3* db, std::string schema, std::string table);
  ~ClipStore();
  ClipStore(const ClipStore&) = delete;
  ClipStore& operator=(const ClipStore&) = delete;

  // Finalizes the statements (before a rename, and at disconnect).
  void close();
  void rename(std::string table);
  // Whether the table keeps shared skeletons in <table>_model (library_models.h).
  StatusOr<bool> shares_skeletons() { return models_.present(); }
  // At the start of a statement's reads: the shared skeletons are read afresh (library_models.h).
  void begin_reads() { models_.forget(); }

  // The header of `clip` (its header row, with its shared skeleton put back
  // in tables that keep them: library_models.h), parsed and checked against its clip row's `binding` (check_header).
  StatusOr<PartialStream> read_header(std::int64_t clip, ClipBinding binding);
  // Fetches the chunks `chunks` (indices into info.chunks) into `s`, each checked against its CRC.
  Status read_chunks(std::int64_t clip, const std::vector<int>& chunks, PartialStream* s);
  // Fetches only the heads of the chunks `chunks` (chunk_head_sizes), as trajectory_reads asks,
  // each checked against the clip row's digest (check_head).
  Status read_heads(std::int64_t clip, const std::vector<int>& chunks, PartialStream* s);

  // Stores `stream` (already checked by read_stream_info, its chunk heads
  // `heads`: chunk_head_sizes) as the rows of `clip`.
  Status write_stream(std::int64_t clip, const std::vector<std::uint8_t>& stream, const StreamInfo& info,
                      const std::vector<std::size_t>& heads);
  // Removes every row of `clip`.
  Status delete_stream(std::int64_t clip);
  // Moves the rows of clip `from` to clip `to` (a rowid change).
  Status move_stream(std::int64_t from, std::int64_t to);

 private:
  StatusOr<sqlite3_stmt*> statement(int which, const char* sql_tail);
  Status sqlite_error(const std::string& what) const;
  StatusOr<std::size_t> fetch(std::int64_t key, std::size_t offset, std::size_t min_size, std::size_t max_size,
                              PartialStream* out, const std::string& what);
  Status for_each_slot(int which, const char* sql, std::int64_t clip, std::int64_t delta, const char* what);
  Status put_row(std::int64_t key, const std::uint8_t* data, std::size_t size);
  // The whole header of a shared header row (`row`, `size` bytes) into *header.
  Status join_shared_header(const std::uint8_t* row, std::size_t size, const ModelReference& ref,
                            const std::string& what, std::vector<std::uint8_t>* header, std::size_t* fetched);

  sqlite3* db_;
  ShadowStatements stmts_;  // of <table>_chunk
  ModelRows models_;
};

}  // namespace motion::sql::library
