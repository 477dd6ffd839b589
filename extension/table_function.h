// Internal to the extension: the machinery shared by the table-valued
// functions (motion_trajectory, motion_positions, motion_joints,
// motion_channels), each an eponymous virtual table in the manner of SQLite's
// ext/misc/series.c.
//
// How it works. A table function's schema is its output columns, then one
// HIDDEN column per argument (SQLite passes `f(a, b)` as constraints
// `arg0 = a AND arg1 = b`), then optional extra HIDDEN output columns.
// xBestIndex takes every usable `=` constraint on an argument column, in any
// subset and order, and hands them to xFilter in argument order; idxNum is the
// bit set of the arguments present (bit i = argument i). A plan that leaves a
// required argument (or any argument constrained with `=`) unusable is
// refused with SQLITE_CONSTRAINT so that SQLite picks a join order that binds
// it. A call with no constraint at all on a required argument is refused the
// same way when the query reads that column somewhere (colUsed): SQLite plans
// each branch of an OR over output columns (`name = 'a' OR name = 'b'`) with
// that branch's terms alone; a query that never names a required argument
// fails with "missing argument". xFilter decodes the stream once (the function's `fill`) and the
// rows are then read from memory; a row's rowid names it in the whole clip
// (TableRows::rowid: node x 2^31 + frame, ...; above bit 53, an ordinal of
// the motion among those the cursor was given lately). Rows come in
// non-decreasing order of the first column, so ORDER BY of that column alone
// costs nothing. A NULL first argument (the motion) gives no rows.
//
// Frame constraints. For a function whose first column is `frame` and which
// takes a frame range (frame_from_arg >= 0), xBestIndex also takes the first
// usable `=`, `>`, `>=`, `<` and `<=` constraint on `frame` (idxNum bits 8..12
// in that order, their values after the arguments' in argv) without omitting
// them: xFilter narrows the decoded range to them (WHERE frame BETWEEN 100 AND
// 199 decodes the covering segments only) and SQLite still checks every row.
// Values that are not numbers narrow nothing.
#pragma once

#include <memory>

#include "motion/codec.h"
#include "motion/skeleton.h"
#include "sql_support.h"

namespace motion::sql {

inline constexpr int kMaxTableArgs = 8;

// The arguments given to one xFilter call: nullptr for an omitted one.
struct TableArgs {
  sqlite3_value* values[kMaxTableArgs] = {};
  sqlite3_value* operator[](int i) const { return values[i]; }
  bool has(int i) const { return !is_null(values[i]); }
  // The frames the query's constraints on `frame` leave (inclusive).
  std::int64_t frame_min = INT64_MIN;
  std::int64_t frame_max = INT64_MAX;
  bool narrowed() const { return frame_min != INT64_MIN || frame_max != INT64_MAX; }
};

// The rows one xFilter call produced, held in memory.
class TableRows {
 public:
  virtual ~TableRows() = default;
  virtual std::int64_t count() const = 0;
  // Sets output column `col` of row `row` (0 <= row < count()); the extra
  // hidden columns follow the visible ones in this numbering.
  virtual void column(sqlite3_context* ctx, std::int64_t row, int col) const = 0;
  // The identity of row `row` among the rows of its motion, below 2^53: the
  // same whatever range the arguments and the constraints on `frame` leave,
  // different for other values of the arguments that change a row (joint,
  // level). SQLite's OR plans merge the rows of several xFilter calls by rowid,
  // which is this and the motion's ordinal (table_functions.cc).
  virtual std::int64_t rowid(std::int64_t row) const { return row; }
};

struct TableFunction {
  const char* name;           // "motion_trajectory"
  const char* columns;        // visible output columns: "frame INTEGER, time REAL, ..."
  int column_count;           // how many
  const char* const* args;    // argument column names, in call order
  int arg_count;              // <= kMaxTableArgs
  int required_args;          // the first this many are required
  const char* extra_columns;  // hidden output columns after the arguments ("" for none)
  int extra_column_count;
  const char* usage;  // "motion_trajectory(m, joint [, from, to])", for messages
  // Builds the rows; args[0] is never NULL here.
  StatusOr<std::unique_ptr<TableRows>> (*fill)(const TableArgs& args);
  int frame_from_arg = -1;  // the `from` argument (then `to`) when column 0 is the frame, else -1
};

// Registers `tf` (static storage) as an eponymous virtual table.
int register_table_function(sqlite3* db, const TableFunction* tf);

// The functions (tvf_*.cc).
extern const TableFunction kTrajectoryFunction;
extern const TableFunction kPositionsFunction;
extern const TableFunction kJointsFunction;
extern const TableFunction kChannelsFunction;

// Helpers for fill functions. `fn` names the function in messages.

// The motion argument args[0] and its header.
struct StreamArg {
  Bytes bytes;
  StreamInfo info;
};
StatusOr<StreamArg> table_stream_arg(const TableArgs& args, const char* fn);

// Frames args[first], args[first + 1] as an inclusive range, defaulting to
// the whole clip of `frames` frames (the codec checks it against the clip),
// then narrowed to args.frame_min..frame_max; `*empty` when nothing is left.
Status table_frame_range(const TableArgs& args, int first, int frames, const char* fn, int* from, int* to, bool* empty);

// A joint given by name (TEXT) or node index (INTEGER, as motion_joints' id).
StatusOr<int> joint_arg(sqlite3_value* v, const Skeleton& sk, const char* fn);

}  // namespace motion::sql
