// motion_library: a virtual table that stores clips split by segment and
// wavelet level, so that a preview, a frame range or a trajectory reads only
// the rows it needs (docs/library.md; idxNum bits in docs/architecture.md).
//
//   CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, style TEXT, options='{"codec":"ikbp","lossless":true}');
//   INSERT INTO lib(name, style, motion) VALUES ('walk', 'happy', readfile('walk.bvh'));
//   SELECT name, frames, bytes FROM lib;
//   SELECT clip FROM lib WHERE name = 'walk' AND level = 3;                         -- 1/8 rate stream
//   SELECT bvh FROM lib WHERE name = 'walk' AND from_frame = 100 AND to_frame = 199;
//   SELECT trajectory FROM lib WHERE name = 'walk' AND joint = 'LeftHand';            -- [[x,y,z],...]
//
// How it works: <table>_clip holds one row per clip (name, user columns, hash,
// stream facts); <table>_chunk holds the stream header and each chunk in a row
// of its own, keyed by (clip, level, chunk). A read fetches the header, asks
// the codec which chunks it needs (needed_chunks), fetches those rows into a
// buffer of the stream's size and decodes from it.
//
// The module's methods, one file per concern, each adding its methods to the
// sqlite3_module (library_declare.cc assembles and registers it):
//   library_declare.cc  xCreate, xConnect, xDisconnect, xDestroy, xRename, xShadowName
//   library_plan.cc     xBestIndex: the idxNum bits below
//   library_read.cc     xOpen, xClose, xFilter, xNext, xEof, xColumn, xRowid; the chunk fetching
//   library_write.cc    xUpdate: insert, update, delete
// This header holds what they share: the table and the idxNum bits.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "library_binding.h"
#include "library_boxes.h"
#include "library_poses.h"
#include "library_schema.h"
#include "library_store.h"
#include "sql_support.h"

namespace motion::sql::library {

// idxNum bits (docs/architecture.md, "The motion library table"): xBestIndex
// sets them, xFilter reads its argv by them (lookup first, then the parameters in bit order).
enum IndexBits : int {
  kByRowid = 1,
  kByName = 2,
  kByHash = 4,
  kHasLevel = 8,
  kHasFrom = 16,
  kHasTo = 32,
  kHasJoint = 64,
  kHasLayer = 128,
};

struct LibraryTable {
  sqlite3_vtab base;  // first: SQLite sees a sqlite3_vtab*
  sqlite3* db;
  std::string schema;
  std::string name;
  TableSpec spec;
  ClipStore store;
  BoxIndex boxes;
  PoseIndex poses;      // pose features (library_poses.h)
  bool command_column;  // has_command_column
  std::optional<bool> digest_column;

  LibraryTable(sqlite3* d, std::string s, std::string n, TableSpec sp)
      : base(), db(d), schema(std::move(s)), name(std::move(n)), spec(std::move(sp)), store(db, schema, name),
        boxes(db, schema, name), poses(db, schema, name), command_column(has_command_column(spec, name)) {}

  // Whether <table>_clip has the digest column (library_binding.h: tables made
  // before it have not, and are read checking the facts alone); asked once.
  StatusOr<bool> has_digest() {
    if (!digest_column) {
      MOTION_ASSIGN_OR_RETURN(const bool has, has_digest_column(db, schema, name));
      digest_column = has;
    }
    return *digest_column;
  }

  int user_columns() const { return static_cast<int>(spec.columns.size()); }
  int hidden_index(Hidden h) const { return 1 + user_columns() + static_cast<int>(h); }
  // The command column's index (when command_column): after the hidden columns.
  int command_index() const { return hidden_index(Hidden::kCount); }
  std::string clip_table() const { return shadow_table(schema, name, "clip"); }
};

inline LibraryTable* as_table(sqlite3_vtab* vt) { return reinterpret_cast<LibraryTable*>(vt); }

// The SQLite code for a failed Status: the connection's own error for SQLite
// failures (kIo from ClipStore: SQLITE_BUSY, SQLITE_FULL, a constraint...), else
// what vtab_status says. The message is "motion: <what>".
inline int fail(sqlite3_vtab* vt, sqlite3* db, const Status& s) {
  const int rc = vtab_status(vt, s);
  if (s.code() == ErrorCode::kIo) {
    const int db_rc = sqlite3_errcode(db);
    if (db_rc != SQLITE_OK && db_rc != SQLITE_ROW && db_rc != SQLITE_DONE) return db_rc;
  }
  return rc;
}

// Each sets its file's methods in `m`.
void add_declare_methods(sqlite3_module* m);  // library_declare.cc
void add_plan_methods(sqlite3_module* m);     // library_plan.cc
void add_read_methods(sqlite3_module* m);     // library_read.cc
void add_write_methods(sqlite3_module* m);    // library_write.cc

// INSERT INTO T(T) VALUES('rebuild' | 'integrity-check') (library_commands.cc).
Status run_command(LibraryTable* t, sqlite3_value* command);

}  // namespace motion::sql::library
