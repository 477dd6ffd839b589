// The eponymous virtual table machinery of table_function.h, and the
// registration of the four table-valued functions.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "table_function.h"

namespace motion::sql {
namespace {

// Whether two values are the same: type and value (the bytes of TEXT and BLOBs).
bool same_value(sqlite3_value* a, sqlite3_value* b) {
  const int type = sqlite3_value_type(a);
  if (type != sqlite3_value_type(b)) return false;
  if (type == SQLITE_INTEGER) return sqlite3_value_int64(a) == sqlite3_value_int64(b);
  if (type == SQLITE_FLOAT) return sqlite3_value_double(a) == sqlite3_value_double(b);
  const void* pa = sqlite3_value_blob(a);
  const void* pb = sqlite3_value_blob(b);
  const int n = sqlite3_value_bytes(a);
  return n == sqlite3_value_bytes(b) && (pa == pb || n == 0 || std::memcmp(pa, pb, static_cast<std::size_t>(n)) == 0);
}

// SQLite runs the branches of an OR of argument sets, `(motion = a AND ...) OR
// (motion = b AND ...)`, one after the other and keeps one row per rowid
// across them: the rows of two motions must differ in rowid, one motion's must
// not. Each motion the table function was given lately (the last kKept,
// compared by value) keeps its ordinal, which goes into the rowid's bits
// 53..61 (TableRows::rowid is below 2^53).
class MotionOrdinals {
 public:
  MotionOrdinals() { seen_.reserve(kKept); }  // so that adding one never allocates
  MotionOrdinals(const MotionOrdinals&) = delete;
  MotionOrdinals& operator=(const MotionOrdinals&) = delete;
  ~MotionOrdinals() { clear(); }

  // Forgets every motion (when no statement reads the table function: the
  // copies go, and the next statement's first motion is 0 again).
  void clear() {
    for (const Seen& s : seen_) sqlite3_value_free(s.value);
    seen_.clear();
    next_ = 0;
  }

  // The ordinal of motion `v` (modulo 512); -1 when out of memory.
  int ordinal_of(sqlite3_value* v) {
    for (std::size_t i = 0; i < seen_.size(); ++i) {
      if (!same_value(seen_[i].value, v)) continue;
      const Seen s = seen_[i];
      seen_.erase(seen_.begin() + static_cast<std::ptrdiff_t>(i));
      seen_.push_back(s);  // the latest last
      return s.ordinal;
    }
    sqlite3_value* copy = sqlite3_value_dup(v);
    if (copy == nullptr) return -1;
    if (seen_.size() == kKept) {
      sqlite3_value_free(seen_.front().value);
      seen_.erase(seen_.begin());
    }
    seen_.push_back({copy, next_});
    next_ = (next_ + 1) % 512;
    return seen_.back().ordinal;
  }

 private:
  static constexpr std::size_t kKept = 8;
  struct Seen {
    sqlite3_value* value;
    int ordinal;
  };
  std::vector<Seen> seen_;
  int next_ = 0;
};

struct Table : sqlite3_vtab {
  const TableFunction* tf = nullptr;
  sqlite3* db = nullptr;  // for the work limits of a call (SqlWorkScope)
  // Shared by its cursors (each branch of an OR plan opens its own), kept
  // while any is open.
  MotionOrdinals motions;
  int open_cursors = 0;
};

struct Cursor : sqlite3_vtab_cursor {
  std::unique_ptr<TableRows> rows;
  std::int64_t row = 0;
  std::int64_t count = 0;
  sqlite3_value* args[kMaxTableArgs] = {};  // copies, for reads of the argument columns
  int ordinal = 0;                          // of the motion of the current rows (MotionOrdinals)

  void clear_args() {
    for (sqlite3_value*& v : args) {
      sqlite3_value_free(v);
      v = nullptr;
    }
  }
};

const TableFunction* function_of(sqlite3_vtab* vtab) { return static_cast<Table*>(vtab)->tf; }

// The constraints on `frame` that narrow the decoded range, in idxNum bit order.
constexpr unsigned char kFrameOps[] = {SQLITE_INDEX_CONSTRAINT_EQ, SQLITE_INDEX_CONSTRAINT_GT,
                                       SQLITE_INDEX_CONSTRAINT_GE, SQLITE_INDEX_CONSTRAINT_LT,
                                       SQLITE_INDEX_CONSTRAINT_LE};
constexpr int kFrameOpCount = 5;
constexpr int kFrameOpShift = 8;

// Narrows [args->frame_min, frame_max] by `frame OP v` (op an index into kFrameOps).
void narrow_frames(int op, sqlite3_value* v, TableArgs* args) {
  // Frames fit in 31 bits: bounds beyond +-2^62 are as good as none.
  constexpr double kFar = 4.6e18;
  const int type = sqlite3_value_numeric_type(v);
  if (type != SQLITE_INTEGER && type != SQLITE_FLOAT) return;
  const double d = sqlite3_value_double(v);
  if (!(d > -kFar && d < kFar)) return;
  const std::int64_t lo = type == SQLITE_INTEGER ? sqlite3_value_int64(v) : static_cast<std::int64_t>(std::ceil(d));
  const std::int64_t hi = type == SQLITE_INTEGER ? sqlite3_value_int64(v) : static_cast<std::int64_t>(std::floor(d));
  std::int64_t& mn = args->frame_min;
  std::int64_t& mx = args->frame_max;
  switch (kFrameOps[op]) {
    case SQLITE_INDEX_CONSTRAINT_EQ:
      mn = std::max(mn, lo);
      mx = std::min(mx, hi);
      break;  // a fraction: lo > hi
    case SQLITE_INDEX_CONSTRAINT_GT: mn = std::max(mn, hi + 1); break;
    case SQLITE_INDEX_CONSTRAINT_GE: mn = std::max(mn, lo); break;
    case SQLITE_INDEX_CONSTRAINT_LT: mx = std::min(mx, lo - 1); break;
    case SQLITE_INDEX_CONSTRAINT_LE: mx = std::min(mx, hi); break;
    default: break;
  }
}

// Whether the query reads column `col` anywhere (sqlite3_index_info.colUsed:
// bit 63 stands for every column from 63 on).
bool column_used(const sqlite3_index_info* info, int col) { return (info->colUsed >> std::min(col, 63) & 1u) != 0; }

int table_connect(sqlite3* db, void* aux, int /*argc*/, const char* const* /*argv*/, sqlite3_vtab** out, char** err) {
  try {
    const auto* tf = static_cast<const TableFunction*>(aux);
    std::string schema = std::string("CREATE TABLE x(") + tf->columns;
    for (int i = 0; i < tf->arg_count; ++i) schema += std::string(", ") + tf->args[i] + " HIDDEN";
    if (tf->extra_column_count > 0) schema += std::string(", ") + tf->extra_columns;
    schema += ")";
    int rc = sqlite3_declare_vtab(db, schema.c_str());
    if (rc != SQLITE_OK) {
      *err = sqlite3_mprintf("motion: %s: cannot declare its columns", tf->name);
      return rc;
    }
    sqlite3_vtab_config(db, SQLITE_VTAB_INNOCUOUS);
    auto* table = new Table();
    table->tf = tf;
    table->db = db;
    *out = table;
    return SQLITE_OK;
  } catch (const std::bad_alloc&) {
    return SQLITE_NOMEM;
  }
}

int table_disconnect(sqlite3_vtab* vtab) {
  delete static_cast<Table*>(vtab);
  return SQLITE_OK;
}

int table_best_index(sqlite3_vtab* vtab, sqlite3_index_info* info) {
  const TableFunction* tf = function_of(vtab);
  int constraint_of_arg[kMaxTableArgs];
  for (int& c : constraint_of_arg) c = -1;
  unsigned given = 0;     // arguments with a usable `=` constraint
  unsigned unusable = 0;  // arguments with an `=` constraint not usable in this plan
  for (int i = 0; i < info->nConstraint; ++i) {
    const auto& c = info->aConstraint[i];
    const int arg = c.iColumn - tf->column_count;
    if (arg < 0 || arg >= tf->arg_count || c.op != SQLITE_INDEX_CONSTRAINT_EQ) continue;
    if (!c.usable) {
      unusable |= 1u << arg;
      continue;
    }
    constraint_of_arg[arg] = i;
    given |= 1u << arg;
  }
  const unsigned required = (1u << tf->required_args) - 1;
  for (int a = 0; a < tf->required_args; ++a) {
    if (((given | unusable) >> a & 1u) != 0) continue;
    // No constraint on a required argument in this call. SQLite plans each
    // branch of an OR (`name = 'Head' OR name = 'Hips'`) with that branch's
    // terms alone (SQLite 3.40; later versions add the others): when the query
    // names the argument's column anywhere (colUsed), another call has it.
    if (column_used(info, tf->column_count + a)) return SQLITE_CONSTRAINT;
    sqlite3_free(vtab->zErrMsg);
    vtab->zErrMsg =
        sqlite3_mprintf("motion: %s: missing argument %s (call it as %s)", tf->name, tf->args[a], tf->usage);
    return SQLITE_ERROR;  // no plan can bind it
  }
  // An argument this plan cannot bind: let SQLite try another join order.
  if ((unusable & ~given) != 0 || (given & required) != required) return SQLITE_CONSTRAINT;
  int next = 1;
  int bound = 0;
  for (int a = 0; a < tf->arg_count; ++a) {
    if (constraint_of_arg[a] < 0) continue;
    info->aConstraintUsage[constraint_of_arg[a]].argvIndex = next++;
    info->aConstraintUsage[constraint_of_arg[a]].omit = 1;
    ++bound;
  }
  unsigned frame_ops = 0;
  if (tf->frame_from_arg >= 0) {
    for (int k = 0; k < kFrameOpCount; ++k) {
      for (int i = 0; i < info->nConstraint; ++i) {
        const auto& c = info->aConstraint[i];
        if (c.iColumn != 0 || !c.usable || c.op != kFrameOps[k]) continue;
        info->aConstraintUsage[i].argvIndex = next++;  // not omitted: SQLite checks the rows too
        frame_ops |= 1u << k;
        break;
      }
    }
  }
  info->idxNum = static_cast<int>(given | frame_ops << kFrameOpShift);
  info->estimatedCost = 1000.0 - bound;
  info->estimatedRows = 1000;
  if (info->nOrderBy == 1 && info->aOrderBy[0].iColumn == 0 && !info->aOrderBy[0].desc) info->orderByConsumed = 1;
  return SQLITE_OK;
}

int table_open(sqlite3_vtab* vtab, sqlite3_vtab_cursor** out) {
  try {
    *out = new Cursor();
    ++static_cast<Table*>(vtab)->open_cursors;
    return SQLITE_OK;
  } catch (const std::bad_alloc&) {
    return SQLITE_NOMEM;
  }
}

int table_close(sqlite3_vtab_cursor* base) {
  auto* cursor = static_cast<Cursor*>(base);
  auto* table = static_cast<Table*>(cursor->pVtab);
  if (--table->open_cursors == 0) table->motions.clear();
  cursor->clear_args();
  delete cursor;
  return SQLITE_OK;
}

int table_filter(sqlite3_vtab_cursor* base, int idx_num, const char* /*idx_str*/, int argc, sqlite3_value** argv) {
  auto* cursor = static_cast<Cursor*>(base);
  return guarded_vtab(cursor->pVtab, static_cast<Table*>(cursor->pVtab)->db, [&]() -> int {
    const TableFunction* tf = function_of(cursor->pVtab);
    cursor->rows.reset();
    cursor->row = 0;
    cursor->count = 0;
    cursor->clear_args();
    TableArgs args;
    int k = 0;
    for (int a = 0; a < tf->arg_count && k < argc; ++a) {
      if ((static_cast<unsigned>(idx_num) >> a & 1u) == 0) continue;
      args.values[a] = argv[k++];
      cursor->args[a] = sqlite3_value_dup(args.values[a]);
      if (cursor->args[a] == nullptr) return SQLITE_NOMEM;
    }
    for (int op = 0; op < kFrameOpCount && k < argc; ++op) {
      if ((static_cast<unsigned>(idx_num) >> (kFrameOpShift + op) & 1u) != 0) narrow_frames(op, argv[k++], &args);
    }
    if (!args.has(0)) return SQLITE_OK;
    cursor->ordinal = static_cast<Table*>(cursor->pVtab)->motions.ordinal_of(args[0]);
    if (cursor->ordinal < 0) return SQLITE_NOMEM;
    StatusOr<std::unique_ptr<TableRows>> rows = tf->fill(args);
    if (!rows.ok()) return vtab_status(cursor->pVtab, rows.status());
    cursor->rows = std::move(rows).value();
    cursor->count = cursor->rows->count();
    return SQLITE_OK;
  });
}

int table_next(sqlite3_vtab_cursor* base) {
  ++static_cast<Cursor*>(base)->row;
  return SQLITE_OK;
}

int table_eof(sqlite3_vtab_cursor* base) {
  const auto* cursor = static_cast<Cursor*>(base);
  return cursor->row >= cursor->count ? 1 : 0;
}

int table_column(sqlite3_vtab_cursor* base, sqlite3_context* ctx, int col) {
  const auto* cursor = static_cast<Cursor*>(base);
  const TableFunction* tf = function_of(cursor->pVtab);
  try {
    if (col < tf->column_count) {
      cursor->rows->column(ctx, cursor->row, col);
    } else if (col < tf->column_count + tf->arg_count) {
      sqlite3_value* v = cursor->args[col - tf->column_count];
      if (v != nullptr) sqlite3_result_value(ctx, v);
    } else {
      cursor->rows->column(ctx, cursor->row, col - tf->arg_count);
    }
  } catch (const std::bad_alloc&) {
    sqlite3_result_error_nomem(ctx);
  }
  return SQLITE_OK;
}

int table_rowid(sqlite3_vtab_cursor* base, sqlite3_int64* rowid) {
  const auto* cursor = static_cast<Cursor*>(base);
  *rowid = (std::int64_t{cursor->ordinal} << 53) | cursor->rows->rowid(cursor->row);
  return SQLITE_OK;
}

sqlite3_module make_module() {
  sqlite3_module m{};
  m.iVersion = 0;
  m.xCreate = nullptr;  // eponymous only: no CREATE VIRTUAL TABLE
  m.xConnect = table_connect;
  m.xBestIndex = table_best_index;
  m.xDisconnect = table_disconnect;
  m.xDestroy = nullptr;
  m.xOpen = table_open;
  m.xClose = table_close;
  m.xFilter = table_filter;
  m.xNext = table_next;
  m.xEof = table_eof;
  m.xColumn = table_column;
  m.xRowid = table_rowid;
  return m;
}

const sqlite3_module kModule = make_module();

}  // namespace

int register_table_function(sqlite3* db, const TableFunction* tf) {
  return sqlite3_create_module_v2(db, tf->name, &kModule, const_cast<TableFunction*>(tf), nullptr);
}

StatusOr<StreamArg> table_stream_arg(const TableArgs& args, const char* fn) {
  const std::string what = std::string(fn) + ": m";
  MOTION_ASSIGN_OR_RETURN(Bytes bytes, stream_arg(args[0], what.c_str()));
  MOTION_ASSIGN_OR_RETURN(StreamInfo info, read_stream_info(bytes.data, bytes.size));
  return StreamArg{bytes, std::move(info)};
}

Status table_frame_range(const TableArgs& args, int first, int frames, const char* fn, int* from, int* to,
                         bool* empty) {
  *from = 0;
  *to = frames - 1;
  *empty = false;
  if (args.has(first)) {
    MOTION_ASSIGN_OR_RETURN(*from, int_arg(args[first], (std::string(fn) + ": from").c_str()));
  }
  if (args.has(first + 1)) {
    MOTION_ASSIGN_OR_RETURN(*to, int_arg(args[first + 1], (std::string(fn) + ": to").c_str()));
  }
  // A bad range given as arguments is reported by the codec; only a valid one is narrowed.
  if (!args.narrowed() || *from < 0 || *to < *from || *to >= frames) return Status();
  const std::int64_t lo = std::max<std::int64_t>(*from, args.frame_min);
  const std::int64_t hi = std::min<std::int64_t>(*to, args.frame_max);
  *empty = lo > hi;
  if (!*empty) {
    *from = static_cast<int>(lo);
    *to = static_cast<int>(hi);
  }
  return Status();
}

StatusOr<int> joint_arg(sqlite3_value* v, const Skeleton& sk, const char* fn) {
  const int type = sqlite3_value_type(v);
  if (type == SQLITE_TEXT) {
    const std::string name(reinterpret_cast<const char*>(sqlite3_value_text(v)),
                           static_cast<std::size_t>(sqlite3_value_bytes(v)));
    const int node = sk.find(name);
    if (node < 0) return Status(ErrorCode::kInvalidArgument, std::string(fn) + ": no joint named '" + name + "'");
    return node;
  }
  if (type == SQLITE_INTEGER) {
    const sqlite3_int64 node = sqlite3_value_int64(v);
    if (node < 0 || node >= sk.node_count()) {
      return Status(ErrorCode::kInvalidArgument, std::string(fn) + ": joint index " + std::to_string(node) +
                                                     " is outside the skeleton's 0.." +
                                                     std::to_string(sk.node_count() - 1));
    }
    return static_cast<int>(node);
  }
  return Status(ErrorCode::kInvalidArgument, std::string(fn) + ": joint must be a name (TEXT) or an index (INTEGER)");
}

int register_table_functions(sqlite3* db) {
  int rc = SQLITE_OK;
  for (const TableFunction* tf : {&kTrajectoryFunction, &kPositionsFunction, &kJointsFunction, &kChannelsFunction}) {
    if (rc == SQLITE_OK) rc = register_table_function(db, tf);
  }
  return rc;
}

}  // namespace motion::sql
