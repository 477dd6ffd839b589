#include "library_boxes.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <optional>
#include <utility>

#include "library_schema.h"
#include "motion/kinematics.h"
#include "shared/library_hash.h"
#include "sql_statement.h"

namespace motion::sql::library {
namespace {

constexpr const char* kSuffixes[] = {"bbox", "boxclip", "skeleton"};

Status sqlite_error(sqlite3* db, const std::string& what) {
  return Status(ErrorCode::kIo, what + ": " + sqlite3_errmsg(db));
}

Status prepare(sqlite3* db, const std::string& sql, Stmt* out) { return prepare_stmt(db, sql, out, sql); }

Status step_done(sqlite3* db, sqlite3_stmt* s, const char* what) {
  if (sqlite3_step(s) != SQLITE_DONE) return sqlite_error(db, what);
  sqlite3_reset(s);
  return Status();
}

// `d` rounded to a float toward -inf (down) or +inf (up), as a double.
double float_down(double d) {
  if (d > static_cast<double>(FLT_MAX)) return static_cast<double>(FLT_MAX);
  if (!(d >= -static_cast<double>(FLT_MAX))) return -HUGE_VAL;
  const float f = static_cast<float>(d);
  const double back = static_cast<double>(f);
  return back > d ? static_cast<double>(std::nextafter(f, -HUGE_VALF)) : back;
}
double float_up(double d) {
  if (d < -static_cast<double>(FLT_MAX)) return -static_cast<double>(FLT_MAX);
  if (!(d <= static_cast<double>(FLT_MAX))) return HUGE_VAL;
  const float f = static_cast<float>(d);
  const double back = static_cast<double>(f);
  return back < d ? static_cast<double>(std::nextafter(f, HUGE_VALF)) : back;
}

int max_level(int bits) { return (1 << bits) - 1; }

// The value of level q of `bits` between lo and hi (q = 0: lo, q = max: hi).
double level_value(double lo, double hi, int q, int bits) {
  const int top = max_level(bits);
  if (q <= 0) return lo;
  if (q >= top) return hi;
  return lo + (hi - lo) * (static_cast<double>(q) / top);
}

// The highest level whose value is <= v (down) or the lowest whose value is >= v (up).
int level_down(double lo, double hi, double v, int bits) {
  const int top = max_level(bits);
  double guess = hi > lo ? std::floor((v - lo) / (hi - lo) * top) : 0;
  int q = std::isfinite(guess) ? static_cast<int>(std::clamp(guess, 0.0, static_cast<double>(top))) : 0;
  while (q > 0 && !(level_value(lo, hi, q, bits) <= v)) --q;
  return q;
}
int level_up(double lo, double hi, double v, int bits) {
  const int top = max_level(bits);
  double guess = hi > lo ? std::ceil((v - lo) / (hi - lo) * top) : top;
  int q = std::isfinite(guess) ? static_cast<int>(std::clamp(guess, 0.0, static_cast<double>(top))) : top;
  while (q < top && !(level_value(lo, hi, q, bits) >= v)) ++q;
  return q;
}

// Bound i (node * 6 + axis * 2 + side) of packed node bytes.
int get_level(const std::uint8_t* p, std::size_t i, int bits) {
  if (bits == 8) return p[i];
  return (p[i / 2] >> (4 * (i % 2))) & 15;
}
void put_level(std::vector<std::uint8_t>* p, std::size_t i, int q, int bits) {
  if (bits == 8) {
    (*p)[i] = static_cast<std::uint8_t>(q);
  } else {
    (*p)[i / 2] = static_cast<std::uint8_t>((*p)[i / 2] | (q << (4 * (i % 2))));
  }
}

}  // namespace

Box bound_points(const std::vector<Eigen::Vector3d>& p, std::size_t begin, std::size_t end, int first_frame) {
  Box b;
  b.first = first_frame;
  b.last = first_frame + static_cast<int>(end - begin) - 1;
  for (int k = 0; k < 3; ++k) {
    b.lo[k] = p[begin][k];
    b.hi[k] = p[begin][k];
  }
  for (std::size_t i = begin + 1; i < end; ++i) {
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = std::min(b.lo[k], p[i][k]);
      b.hi[k] = std::max(b.hi[k], p[i][k]);
    }
  }
  return b;
}

bool box_holds(const Box& outer, const Box& inner) {
  for (int k = 0; k < 3; ++k) {
    if (!(outer.lo[k] <= inner.lo[k] && outer.hi[k] >= inner.hi[k])) return false;
  }
  return outer.first <= inner.first && outer.last >= inner.last;
}

std::size_t node_bytes(std::int64_t nodes, int bits) {
  return (static_cast<std::size_t>(nodes) * 6 * static_cast<std::size_t>(bits) + 7) / 8;
}

Box node_box(const Box& body, const std::uint8_t* nodes, int node, int bits) {
  Box b;
  b.first = body.first;
  b.last = body.last;
  const std::size_t at = static_cast<std::size_t>(node) * 6;
  for (int k = 0; k < 3; ++k) {
    const std::size_t i = at + 2 * static_cast<std::size_t>(k);
    b.lo[k] = level_value(body.lo[k], body.hi[k], get_level(nodes, i, bits), bits);
    b.hi[k] = level_value(body.lo[k], body.hi[k], get_level(nodes, i + 1, bits), bits);
  }
  return b;
}

StatusOr<std::vector<BlockBoxes>> stream_blocks(const std::uint8_t* data, std::size_t size, const StreamInfo& info,
                                                const Clip* decoded) {
  const int nodes = info.skeleton.node_count();
  const int frames = info.frames;
  if (nodes > kMaxBoxNodes || (frames + kBoxFrames - 1) / kBoxFrames > kMaxBoxBlocks) {
    return Status(ErrorCode::kLimit, "a clip of " + std::to_string(nodes) + " nodes and " + std::to_string(frames) +
                                         " frames is more than the spatial index holds (" +
                                         std::to_string(kMaxBoxNodes) + " nodes, " +
                                         std::to_string(kMaxBoxBlocks * kBoxFrames) + " frames)");
  }
  std::vector<BlockBoxes> out;
  if (frames <= 0 || nodes <= 0) return out;
  std::optional<Clip> own;
  if (decoded == nullptr) {
    MOTION_ASSIGN_OR_RETURN(own, decode_stream(data, size));
    decoded = &*own;
  }
  MOTION_ASSIGN_OR_RETURN(std::vector<Eigen::Vector3d> all, world_positions(*decoded, 0, frames - 1));
  const int blocks = (frames + kBoxFrames - 1) / kBoxFrames;
  // boxes[block * nodes + node]: each node's exact box in each block.
  std::vector<Box> boxes(static_cast<std::size_t>(blocks) * static_cast<std::size_t>(nodes));
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(frames));
  for (int n = 0; n < nodes; ++n) {
    MOTION_ASSIGN_OR_RETURN(TrajectoryReads reads, trajectory_reads(data, size, n, 0, frames - 1));
    if (reads.heads_only) {
      // A tip of a lossy IKBP stream: what decode_trajectory reads is its tip stream.
      MOTION_ASSIGN_OR_RETURN(p, decode_trajectory(data, size, n, 0, frames - 1));
    } else {
      for (int f = 0; f < frames; ++f) {
        p[static_cast<std::size_t>(f)] =
            all[static_cast<std::size_t>(f) * static_cast<std::size_t>(nodes) + static_cast<std::size_t>(n)];
      }
    }
    for (int b = 0; b < blocks; ++b) {
      const int first = b * kBoxFrames;
      const int end = std::min(frames, first + kBoxFrames);
      boxes[static_cast<std::size_t>(b) * static_cast<std::size_t>(nodes) + static_cast<std::size_t>(n)] =
          bound_points(p, static_cast<std::size_t>(first), static_cast<std::size_t>(end), first);
    }
  }
  for (int b = 0; b < blocks; ++b) {
    const Box* nb = &boxes[static_cast<std::size_t>(b) * static_cast<std::size_t>(nodes)];
    BlockBoxes block;
    block.block = b;
    block.body = nb[0];
    for (int n = 1; n < nodes; ++n) {
      for (int k = 0; k < 3; ++k) {
        block.body.lo[k] = std::min(block.body.lo[k], nb[n].lo[k]);
        block.body.hi[k] = std::max(block.body.hi[k], nb[n].hi[k]);
      }
    }
    for (int k = 0; k < 3; ++k) {
      block.body.lo[k] = float_down(block.body.lo[k]);
      block.body.hi[k] = float_up(block.body.hi[k]);
    }
    block.nodes.assign(node_bytes(nodes, kBoundBits), 0);
    for (int n = 0; n < nodes; ++n) {
      for (int k = 0; k < 3; ++k) {
        const double lo = block.body.lo[k];
        const double hi = block.body.hi[k];
        const std::size_t i = static_cast<std::size_t>(n) * 6 + 2 * static_cast<std::size_t>(k);
        put_level(&block.nodes, i, level_down(lo, hi, nb[n].lo[k], kBoundBits), kBoundBits);
        put_level(&block.nodes, i + 1, level_up(lo, hi, nb[n].hi[k], kBoundBits), kBoundBits);
      }
    }
    out.push_back(std::move(block));
  }
  return out;
}

std::vector<std::uint8_t> pack_names(const Skeleton& sk) {
  std::vector<std::uint8_t> out;
  for (const Node& n : sk.nodes) {
    const auto len = static_cast<std::uint32_t>(n.name.size());
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(len >> (8 * i)));
    out.insert(out.end(), n.name.begin(), n.name.end());
  }
  return out;
}

std::vector<std::string> unpack_names(const void* data, std::size_t size) {
  std::vector<std::string> out;
  const auto* p = static_cast<const std::uint8_t*>(data);
  std::size_t at = 0;
  while (at + 4 <= size) {
    std::uint32_t len = 0;
    for (int i = 0; i < 4; ++i) len |= std::uint32_t{p[at + static_cast<std::size_t>(i)]} << (8 * i);
    at += 4;
    if (len > size - at) break;
    out.emplace_back(reinterpret_cast<const char*>(p + at), len);
    at += len;
  }
  return out;
}

std::int64_t header_hash(const std::uint8_t* data, const StreamInfo& info) {
  return ::motion::library::content_hash_sql(data, info.header_bytes);
}

std::string create_box_tables_sql(const std::string& schema, const std::string& table) {
  return "CREATE VIRTUAL TABLE " + shadow_table(schema, table, "bbox") +
         " USING rtree(id, x0, x1, y0, y1, z0, z1, +nodes);"
         "CREATE TABLE " +
         shadow_table(schema, table, "boxclip") +
         "(clip INTEGER PRIMARY KEY, skeleton INTEGER NOT NULL, frames INTEGER NOT NULL, nodes INTEGER NOT NULL, "
         "block INTEGER NOT NULL, bits INTEGER NOT NULL, header INTEGER NOT NULL);"
         "CREATE TABLE " +
         shadow_table(schema, table, "skeleton") + "(id INTEGER PRIMARY KEY, names BLOB NOT NULL UNIQUE);";
}

std::string BoxIndex::table(const char* suffix) const { return shadow_table(schema_, table_, suffix); }

Status BoxIndex::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    Status s(ErrorCode::kIo, err ? err : sqlite3_errmsg(db_));
    sqlite3_free(err);
    return s;
  }
  return Status();
}

StatusOr<int> BoxIndex::tables_present() const {
  Stmt s;
  MOTION_RETURN_IF_ERROR(prepare(db_,
                                 "SELECT count(*) FROM " + quote_identifier(schema_) +
                                     ".sqlite_master WHERE type = 'table' AND name IN (?1, ?2, ?3)",
                                 &s));
  for (int i = 0; i < 3; ++i) {
    const std::string name = table_ + "_" + kSuffixes[i];
    sqlite3_bind_text(s.s, i + 1, name.c_str(), -1, SQLITE_TRANSIENT);
  }
  if (sqlite3_step(s.s) != SQLITE_ROW) return sqlite_error(db_, "looking up the index tables");
  return sqlite3_column_int(s.s, 0);
}

StatusOr<bool> BoxIndex::present() const {
  MOTION_ASSIGN_OR_RETURN(const int n, tables_present());
  if (n == 0) return false;
  if (n == 3) return true;
  return Status(ErrorCode::kCorrupt, table_ +
                                         ": some of its index tables (_bbox, _boxclip, _skeleton) are missing; "
                                         "INSERT INTO " +
                                         table_ + "(" + table_ + ") VALUES('rebuild') makes them again");
}

Status BoxIndex::drop() const {
  std::string sql;
  for (const char* suffix : kSuffixes) sql += "DROP TABLE IF EXISTS " + table(suffix) + ";";
  return exec(sql);
}

Status BoxIndex::create() const {
  MOTION_RETURN_IF_ERROR(drop());
  return exec(create_box_tables_sql(schema_, table_));
}

Status BoxIndex::rename(const std::string& to) const {
  MOTION_ASSIGN_OR_RETURN(const int n, tables_present());
  if (n == 0) return Status();
  std::string sql;
  for (const char* suffix : kSuffixes) {
    sql += "ALTER TABLE " + table(suffix) + " RENAME TO " + quote_identifier(to + "_" + suffix) + ";";
  }
  return exec(sql);
}

StatusOr<std::int64_t> BoxIndex::skeleton_id(const Skeleton& sk) const {
  const std::vector<std::uint8_t> names = pack_names(sk);
  Stmt find;
  MOTION_RETURN_IF_ERROR(prepare(db_, "SELECT id FROM " + table("skeleton") + " WHERE names = ?1", &find));
  sqlite3_bind_blob64(find.s, 1, names.data(), names.size(), SQLITE_STATIC);
  const int rc = sqlite3_step(find.s);
  if (rc == SQLITE_ROW) return static_cast<std::int64_t>(sqlite3_column_int64(find.s, 0));
  if (rc != SQLITE_DONE) return sqlite_error(db_, "looking up a skeleton");
  Stmt add;
  MOTION_RETURN_IF_ERROR(prepare(db_, "INSERT INTO " + table("skeleton") + "(names) VALUES(?1)", &add));
  sqlite3_bind_blob64(add.s, 1, names.data(), names.size(), SQLITE_STATIC);
  MOTION_RETURN_IF_ERROR(step_done(db_, add.s, "storing a skeleton"));
  return static_cast<std::int64_t>(sqlite3_last_insert_rowid(db_));
}

Status BoxIndex::add(std::int64_t clip, const std::uint8_t* data, std::size_t size, const StreamInfo& info,
                     const Clip* decoded) const {
  MOTION_ASSIGN_OR_RETURN(const std::vector<BlockBoxes> blocks, stream_blocks(data, size, info, decoded));
  MOTION_ASSIGN_OR_RETURN(const std::int64_t skeleton, skeleton_id(info.skeleton));
  Stmt row;
  MOTION_RETURN_IF_ERROR(
      prepare(db_,
              "INSERT INTO " + table("boxclip") +
                  "(clip, skeleton, frames, nodes, block, bits, header) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7)",
              &row));
  sqlite3_bind_int64(row.s, 1, clip);
  sqlite3_bind_int64(row.s, 2, skeleton);
  sqlite3_bind_int(row.s, 3, info.frames);
  sqlite3_bind_int(row.s, 4, info.skeleton.node_count());
  sqlite3_bind_int(row.s, 5, kBoxFrames);
  sqlite3_bind_int(row.s, 6, kBoundBits);
  sqlite3_bind_int64(row.s, 7, header_hash(data, info));
  MOTION_RETURN_IF_ERROR(step_done(db_, row.s, "storing a clip's index row"));
  Stmt put;
  MOTION_RETURN_IF_ERROR(
      prepare(db_, "INSERT INTO " + table("bbox") + " VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)", &put));
  for (const BlockBoxes& b : blocks) {
    sqlite3_bind_int64(put.s, 1, box_id(clip, b.block));
    for (int k = 0; k < 3; ++k) {
      sqlite3_bind_double(put.s, 2 + 2 * k, b.body.lo[k]);
      sqlite3_bind_double(put.s, 3 + 2 * k, b.body.hi[k]);
    }
    sqlite3_bind_blob64(put.s, 8, b.nodes.data(), b.nodes.size(), SQLITE_STATIC);
    MOTION_RETURN_IF_ERROR(step_done(db_, put.s, "storing a box"));
  }
  return release_rtree();
}

Status BoxIndex::release_rtree() const {
  // A statement that writes several rows and may abort opens a statement journal, and
  // SQLite then calls xSavepoint of every virtual table in the transaction: the R*Tree's
  // closes its node blob. This one writes nothing.
  return exec("INSERT INTO " + table("skeleton") + " SELECT * FROM " + table("skeleton") + " WHERE 0");
}

StatusOr<std::int64_t> BoxIndex::blocks_of(std::int64_t clip) const {
  Stmt row;
  MOTION_RETURN_IF_ERROR(prepare(db_, "SELECT frames, block FROM " + table("boxclip") + " WHERE clip = ?1", &row));
  sqlite3_bind_int64(row.s, 1, clip);
  const int rc = sqlite3_step(row.s);
  if (rc == SQLITE_DONE) return std::int64_t{0};
  if (rc != SQLITE_ROW) return sqlite_error(db_, "reading a clip's index row");
  const std::int64_t frames = sqlite3_column_int64(row.s, 0);
  const std::int64_t block = std::max<std::int64_t>(sqlite3_column_int64(row.s, 1), 1);
  return std::clamp<std::int64_t>((frames + block - 1) / block, 0, kMaxBoxBlocks);
}

Status BoxIndex::each_box(std::int64_t from, std::int64_t to, const std::string& box_sql, const std::string& clip_sql,
                          const char* what) const {
  MOTION_ASSIGN_OR_RETURN(const std::int64_t blocks, blocks_of(from));
  Stmt each;
  MOTION_RETURN_IF_ERROR(prepare(db_, box_sql, &each));
  const bool moves = sqlite3_bind_parameter_count(each.s) >= 2;
  for (std::int64_t b = 0; b < blocks; ++b) {
    sqlite3_bind_int64(each.s, 1, box_id(from, b));
    if (moves) sqlite3_bind_int64(each.s, 2, box_id(to, b));
    MOTION_RETURN_IF_ERROR(step_done(db_, each.s, what));
  }
  Stmt row;
  MOTION_RETURN_IF_ERROR(prepare(db_, clip_sql, &row));
  sqlite3_bind_int64(row.s, 1, from);
  if (sqlite3_bind_parameter_count(row.s) >= 2) sqlite3_bind_int64(row.s, 2, to);
  MOTION_RETURN_IF_ERROR(step_done(db_, row.s, what));
  return release_rtree();
}

Status BoxIndex::remove(std::int64_t clip) const {
  return each_box(clip, clip, "DELETE FROM " + table("bbox") + " WHERE id = ?1",
                  "DELETE FROM " + table("boxclip") + " WHERE clip = ?1", "deleting a clip's boxes");
}

Status BoxIndex::move(std::int64_t from, std::int64_t to) const {
  return each_box(from, to, "UPDATE " + table("bbox") + " SET id = ?2 WHERE id = ?1",
                  "UPDATE " + table("boxclip") + " SET clip = ?2 WHERE clip = ?1", "moving a clip's boxes");
}

}  // namespace motion::sql::library
