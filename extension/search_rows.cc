#include "search_rows.h"

#include <algorithm>
#include <cctype>
#include <optional>
#include <utility>

#include "library_binding.h"
#include "library_lookup.h"
#include "library_schema.h"

namespace motion::sql::search {
namespace {

using library::BoxIndex;
using library::ClipBinding;
using library::ClipStore;
using library::PartialStream;

constexpr const char* kFn = "motion_search";
constexpr std::size_t kCachedBlocks = 4096;  // decoded blocks a cursor keeps (a search of one clip)

// A statement of the cursor's cache (SearchCache::statements), reset when done with.
struct Stmt {
  sqlite3_stmt* s = nullptr;
  ~Stmt() {
    if (s) {
      sqlite3_reset(s);
      sqlite3_clear_bindings(s);
    }
  }
};

Status prepare(sqlite3* db, SearchCache* cache, const std::string& sql, Stmt* out) {
  sqlite3_stmt*& slot = cache->statements[sql];
  if (!slot && sqlite3_prepare_v3(db, sql.c_str(), -1, SQLITE_PREPARE_PERSISTENT, &slot, nullptr) != SQLITE_OK) {
    return Status(ErrorCode::kIo, std::string(kFn) + ": " + sqlite3_errmsg(db));
  }
  out->s = slot;
  return Status();
}

Status bad(const std::string& what) { return Status(ErrorCode::kInvalidArgument, std::string(kFn) + ": " + what); }

std::string text_of(sqlite3_value* v) {
  return std::string(reinterpret_cast<const char*>(sqlite3_value_text(v)),
                     static_cast<std::size_t>(sqlite3_value_bytes(v)));
}

// The node `joint` names in a skeleton of these node names, or -1.
int node_in(const std::vector<std::string>& names, sqlite3_value* joint) {
  if (sqlite3_value_type(joint) == SQLITE_INTEGER) {
    const sqlite3_int64 n = sqlite3_value_int64(joint);
    return n >= 0 && n < static_cast<sqlite3_int64>(names.size()) ? static_cast<int>(n) : -1;
  }
  const std::string name = text_of(joint);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<std::string> names_of(const Skeleton& sk) {
  std::vector<std::string> out;
  for (const Node& n : sk.nodes) out.push_back(n.name);
  return out;
}

// One clip to search: its node for the joint and, with an index, the blocks whose boxes can match.
struct Candidate {
  std::int64_t clip = 0;
  int node = -1;
  std::int64_t frames = 0;
  int block_frames = 0;  // indexed tables: the clip's block length, its bits per bound and node count
  int bits = 0;
  std::int64_t nodes = 0;
  std::map<std::int64_t, library::Box> blocks;  // block -> the node's box in it (indexed tables)
};

class Searcher {
 public:
  Searcher(sqlite3* db, std::string table, sqlite3_value* joint, const Bounds& b, SearchCache* cache)
      : db_(db), table_(std::move(table)), joint_(joint), b_(b), cache_(cache), store_(*cache->store),
        index_(db, "main", table_) {}

  StatusOr<SearchResult> run() {
    if (!cache_->indexed) {
      MOTION_ASSIGN_OR_RETURN(const bool present, index_.present());
      cache_->indexed = present;
    }
    const bool indexed = *cache_->indexed;
    std::optional<std::int64_t> only;
    if (b_.name) {
      MOTION_ASSIGN_OR_RETURN(only, clip_named(*b_.name));
      if (!only) return SearchResult();
    }
    std::vector<Candidate> clips;
    bool any_clip = false;
    if (indexed) {
      MOTION_ASSIGN_OR_RETURN(clips, indexed_clips(only, &any_clip));
      MOTION_RETURN_IF_ERROR(only ? boxes_by_id(&clips) : boxes_by_rtree(&clips));
    } else {
      MOTION_ASSIGN_OR_RETURN(clips, all_clips(only, &any_clip));
    }
    if (any_clip && clips.empty()) {
      return bad("joint: no clip of " + table_ + " has a joint " +
                 (sqlite3_value_type(joint_) == SQLITE_INTEGER ? "index " + text_of(joint_)
                                                               : "named '" + text_of(joint_) + "'"));
    }
    SearchResult out;
    // Room for every row the candidates can give, at once (growing by doubling costs as much as the decode).
    std::size_t most = 0;
    for (const Candidate& c : clips) {
      most +=
          static_cast<std::size_t>(indexed ? static_cast<std::int64_t>(c.blocks.size()) * c.block_frames : c.frames);
    }
    out.rows.reserve(std::min<std::size_t>(most, std::size_t{1} << 24));
    for (Candidate& c : clips) {
      if (indexed && c.blocks.empty()) continue;
      MOTION_RETURN_IF_ERROR(scan(c, indexed, &out));
    }
    return out;
  }

 private:
  StatusOr<std::optional<std::int64_t>> clip_named(const std::string& name) {
    Stmt s;
    MOTION_RETURN_IF_ERROR(prepare(
        db_, cache_, "SELECT id FROM " + library::shadow_table("main", table_, "clip") + " WHERE name = ?1", &s));
    sqlite3_bind_text(s.s, 1, name.c_str(), static_cast<int>(name.size()), SQLITE_TRANSIENT);
    if (sqlite3_step(s.s) != SQLITE_ROW) return std::optional<std::int64_t>();
    return std::optional<std::int64_t>(sqlite3_column_int64(s.s, 0));
  }

  // The frames of a clip the bounds on `frame` leave.
  std::pair<std::int64_t, std::int64_t> frame_window(std::int64_t frames) const {
    const Bound& f = b_.col[kFrame];
    std::int64_t lo = 0;
    std::int64_t hi = frames - 1;
    if (f.lo > 0) lo = std::max<std::int64_t>(lo, static_cast<std::int64_t>(std::min(std::ceil(f.lo), 4e18)));
    if (f.hi < static_cast<double>(hi)) hi = static_cast<std::int64_t>(std::max(std::floor(f.hi), -1.0));
    return {lo, hi};
  }

  // Indexed tables: the clips of <t>_boxclip whose skeleton has the joint.
  StatusOr<std::vector<Candidate>> indexed_clips(std::optional<std::int64_t> only, bool* any) {
    std::map<std::int64_t, std::pair<int, std::size_t>> node_of_skeleton;  // -> node, node count
    Stmt k;
    MOTION_RETURN_IF_ERROR(prepare(db_, cache_, "SELECT id, names FROM " + index_.table("skeleton"), &k));
    while (sqlite3_step(k.s) == SQLITE_ROW) {
      const std::vector<std::string> names =
          library::unpack_names(sqlite3_column_blob(k.s, 1), static_cast<std::size_t>(sqlite3_column_bytes(k.s, 1)));
      node_of_skeleton[sqlite3_column_int64(k.s, 0)] = {node_in(names, joint_), names.size()};
    }
    Stmt c;
    MOTION_RETURN_IF_ERROR(prepare(db_, cache_,
                                   "SELECT clip, skeleton, frames, nodes, block, bits FROM " + index_.table("boxclip") +
                                       (only ? " WHERE clip = ?1" : " ORDER BY clip"),
                                   &c));
    if (only) sqlite3_bind_int64(c.s, 1, *only);
    std::vector<Candidate> out;
    while (sqlite3_step(c.s) == SQLITE_ROW) {
      *any = true;
      const auto it = node_of_skeleton.find(sqlite3_column_int64(c.s, 1));
      if (it == node_of_skeleton.end()) {
        return damaged("the index row of clip rowid " + std::to_string(sqlite3_column_int64(c.s, 0)) +
                       " names no stored skeleton");
      }
      Candidate cand;
      cand.clip = sqlite3_column_int64(c.s, 0);
      cand.node = it->second.first;
      cand.frames = sqlite3_column_int64(c.s, 2);
      cand.nodes = sqlite3_column_int64(c.s, 3);
      const std::int64_t block = sqlite3_column_int64(c.s, 4);
      const std::int64_t bits = sqlite3_column_int64(c.s, 5);
      if (cand.nodes != static_cast<std::int64_t>(it->second.second) || block < 1 || block > (1 << 16) ||
          (bits != 4 && bits != 8) || cand.frames < 0 || cand.frames > block * library::kMaxBoxBlocks) {
        return damaged("the index row of clip rowid " + std::to_string(cand.clip) + " is not a valid one");
      }
      cand.block_frames = static_cast<int>(block);
      cand.bits = static_cast<int>(bits);
      if (cand.node < 0) continue;
      out.push_back(std::move(cand));
    }
    if (only && !*any) return damaged("clip rowid " + std::to_string(*only) + " has no index row");
    return out;
  }

  Status damaged(const std::string& what) const {
    return Status(ErrorCode::kCorrupt, std::string(kFn) + ": library '" + table_ + "': " + what +
                                           ": the spatial index is damaged (INSERT INTO " + table_ + "(" + table_ +
                                           ") VALUES('integrity-check') reports it, VALUES('rebuild') mends it)");
  }

  bool box_can_match(const library::Box& box) const {
    for (int k = 0; k < 3; ++k) {
      const Bound& q = b_.col[kX + k];
      if (box.hi[k] < q.lo || box.lo[k] > q.hi) return false;
    }
    return true;
  }

  // Block `block` of candidate `c` from a row of <table>_bbox (x0, x1, y0, y1,
  // z0, z1, nodes from column `first` on): kept when the node's box in it can match.
  Status consider(Candidate* c, std::int64_t block, sqlite3_stmt* s, int first) {
    library::Box body;
    for (int k = 0; k < 3; ++k) {
      body.lo[k] = sqlite3_column_double(s, first + 2 * k);
      body.hi[k] = sqlite3_column_double(s, first + 2 * k + 1);
    }
    const std::int64_t from = block * c->block_frames;
    const void* nodes = sqlite3_column_blob(s, first + 6);
    const auto bytes = static_cast<std::size_t>(sqlite3_column_bytes(s, first + 6));
    if (from >= c->frames || sqlite3_column_type(s, first + 6) != SQLITE_BLOB ||
        bytes != library::node_bytes(c->nodes, c->bits)) {
      return damaged("clip rowid " + std::to_string(c->clip) + ": the box of block " + std::to_string(block) +
                     " is not one of its blocks' boxes");
    }
    body.first = static_cast<int>(from);
    body.last = static_cast<int>(std::min(c->frames, from + c->block_frames) - 1);
    const auto [lo, hi] = frame_window(c->frames);
    if (body.last < lo || body.first > hi) return Status();
    const library::Box box = library::node_box(body, static_cast<const std::uint8_t*>(nodes), c->node, c->bits);
    if (box_can_match(box)) c->blocks[block] = box;
    return Status();
  }

  // One clip (a name constraint): its boxes by id, over the frames left.
  Status boxes_by_id(std::vector<Candidate>* clips) {
    Stmt s;
    MOTION_RETURN_IF_ERROR(prepare(
        db_, cache_, "SELECT x0, x1, y0, y1, z0, z1, nodes FROM " + index_.table("bbox") + " WHERE id = ?1", &s));
    for (Candidate& c : *clips) {
      const auto [lo, hi] = frame_window(c.frames);
      for (std::int64_t block = lo / c.block_frames; lo <= hi && block <= hi / c.block_frames; ++block) {
        sqlite3_reset(s.s);
        sqlite3_bind_int64(s.s, 1, library::box_id(c.clip, block));
        if (sqlite3_step(s.s) != SQLITE_ROW) {
          return damaged("clip rowid " + std::to_string(c.clip) + ": the box of block " + std::to_string(block) +
                         " is missing");
        }
        MOTION_RETURN_IF_ERROR(consider(&c, block, s.s, 0));
      }
    }
    return Status();
  }

  // Every clip: the R*Tree's boxes that overlap the bounds.
  Status boxes_by_rtree(std::vector<Candidate>* clips) {
    std::map<std::int64_t, Candidate*> by_clip;
    for (Candidate& c : *clips) by_clip[c.clip] = &c;
    if (clips->empty()) return Status();
    Stmt s;
    MOTION_RETURN_IF_ERROR(prepare(db_, cache_,
                                   "SELECT id, x0, x1, y0, y1, z0, z1, nodes FROM " + index_.table("bbox") +
                                       " WHERE x1 >= ?1 AND x0 <= ?2 AND y1 >= ?3 AND y0 <= ?4 AND z1 >= ?5 AND "
                                       "z0 <= ?6",
                                   &s));
    for (int k = 0; k < 3; ++k) {
      const Bound& q = b_.col[kX + k];
      sqlite3_bind_double(s.s, 1 + 2 * k, q.lo);
      sqlite3_bind_double(s.s, 2 + 2 * k, q.hi);
    }
    int rc;
    while ((rc = sqlite3_step(s.s)) == SQLITE_ROW) {
      const std::int64_t id = sqlite3_column_int64(s.s, 0);
      const auto it = by_clip.find(library::box_clip(id));
      if (it == by_clip.end()) continue;
      MOTION_RETURN_IF_ERROR(consider(it->second, library::box_block(id), s.s, 1));
    }
    if (rc != SQLITE_DONE) return Status(ErrorCode::kIo, std::string(kFn) + ": " + sqlite3_errmsg(db_));
    return Status();
  }

  // Tables without an index: every clip that has the joint, whole (or the frames left).
  StatusOr<std::vector<Candidate>> all_clips(std::optional<std::int64_t> only, bool* any) {
    Stmt c;
    MOTION_RETURN_IF_ERROR(prepare(
        db_, cache_,
        "SELECT id FROM " + library::shadow_table("main", table_, "clip") + (only ? " WHERE id = ?1" : " ORDER BY id"),
        &c));
    if (only) sqlite3_bind_int64(c.s, 1, *only);
    std::vector<Candidate> out;
    while (sqlite3_step(c.s) == SQLITE_ROW) {
      *any = true;
      Candidate cand;
      cand.clip = sqlite3_column_int64(c.s, 0);
      MOTION_ASSIGN_OR_RETURN(PartialStream h, header(cand.clip));
      cand.node = node_in(names_of(h.info.skeleton), joint_);
      cand.frames = h.info.frames;
      if (cand.node >= 0) out.push_back(std::move(cand));
    }
    return out;
  }

  // The clip row's name and binding, then its header row checked against it.
  StatusOr<PartialStream> header(std::int64_t clip) {
    if (!cache_->digest) {
      MOTION_ASSIGN_OR_RETURN(const bool has, library::has_digest_column(db_, "main", table_));
      cache_->digest = has;
    }
    const bool digest = *cache_->digest;
    Stmt s;
    MOTION_RETURN_IF_ERROR(prepare(db_, cache_,
                                   std::string("SELECT name, frames, frame_time, codec, mode, levels, bytes, ") +
                                       (digest ? "digest" : "NULL") + " FROM " +
                                       library::shadow_table("main", table_, "clip") + " WHERE id = ?1",
                                   &s));
    sqlite3_bind_int64(s.s, 1, clip);
    if (sqlite3_step(s.s) != SQLITE_ROW) {
      return damaged("clip rowid " + std::to_string(clip) + " has boxes but no clip row");
    }
    const std::string name = reinterpret_cast<const char*>(sqlite3_column_text(s.s, 0));
    cache_->names[clip] = name;
    ClipBinding binding = library::read_binding(s.s, 1, digest, "clip '" + name + "'");
    return store_.read_header(clip, std::move(binding));
  }

  // Positions of `node` over frames from..to, read as the trajectory column reads them.
  StatusOr<std::vector<Eigen::Vector3d>> decode(std::int64_t clip, PartialStream* s, int node, int from, int to) {
    StatusOr<TrajectoryReads> reads = trajectory_reads(s->bytes.data(), s->info.header_bytes, node, from, to);
    if (!reads.ok()) return Status(reads.status().code(), s->binding.what + ": " + reads.status().message());
    const bool heads_alone = reads->heads_only && s->binding.digest;
    MOTION_RETURN_IF_ERROR(heads_alone ? store_.read_heads(clip, reads->chunks, s)
                                       : store_.read_chunks(clip, reads->chunks, s));
    StatusOr<std::vector<Eigen::Vector3d>> p = decode_trajectory(s->bytes.data(), s->bytes.size(), node, from, to);
    if (!p.ok()) return Status(p.status().code(), s->binding.what + ": " + p.status().message());
    return p;
  }

  // The rows of positions p[begin..end) (frames first..), filtered by the bounds.
  void emit(const Candidate& c, int name, int first, const std::vector<Eigen::Vector3d>& p, std::size_t begin,
            std::size_t end, SearchResult* out) const {
    for (std::size_t i = begin; i < end; ++i) {
      const int frame = first + static_cast<int>(i - begin);
      if (!b_.col[kFrame].holds(frame)) continue;
      if (!b_.col[kX].holds(p[i].x()) || !b_.col[kY].holds(p[i].y()) || !b_.col[kZ].holds(p[i].z())) continue;
      out->rows.push_back(Row{c.clip, name, frame, p[i]});
    }
  }

  Status scan(const Candidate& c, bool indexed, SearchResult* out) {
    std::optional<PartialStream> s;
    auto open = [&]() -> Status {
      if (s) return Status();
      MOTION_ASSIGN_OR_RETURN(PartialStream h, header(c.clip));
      s = std::move(h);
      if (indexed) MOTION_RETURN_IF_ERROR(check_index_row(c.clip, *s));
      return Status();
    };
    if (!indexed) {
      const auto [lo, hi] = frame_window(c.frames);
      if (lo > hi) return Status();
      MOTION_RETURN_IF_ERROR(open());
      MOTION_ASSIGN_OR_RETURN(std::vector<Eigen::Vector3d> p,
                              decode(c.clip, &*s, c.node, static_cast<int>(lo), static_cast<int>(hi)));
      out->names.push_back(cache_->names[c.clip]);
      emit(c, static_cast<int>(out->names.size()) - 1, static_cast<int>(lo), p, 0, p.size(), out);
      return Status();
    }
    int name = -1;
    auto name_index = [&] {
      if (name < 0) {
        out->names.push_back(cache_->names[c.clip]);
        name = static_cast<int>(out->names.size()) - 1;
      }
      return name;
    };
    auto key = [&](std::int64_t block) { return std::make_tuple(c.clip, c.node, block); };
    // Only a search of one clip (the inner side of a join, called again per outer row) keeps what it decodes.
    const bool keep = b_.name.has_value();
    auto cached = [&](std::int64_t block) { return keep && cache_->blocks.count(key(block)) != 0; };
    for (auto run = c.blocks.begin(); run != c.blocks.end();) {
      if (cached(run->first)) {
        const std::vector<Eigen::Vector3d>& p = cache_->blocks.find(key(run->first))->second;
        emit(c, name_index(), static_cast<int>(run->first * c.block_frames), p, 0, p.size(), out);
        ++run;
        continue;
      }
      // Blocks not decoded yet, consecutive or with gaps shorter than a segment (no chunk lies wholly
      // in a gap: the decode reads no chunk more): one decode. A tip's decode stops at the last.
      MOTION_RETURN_IF_ERROR(open());
      const std::int64_t segment = std::max(1, s->info.segment_frames);
      auto stop = std::next(run);
      while (stop != c.blocks.end() && !cached(stop->first) &&
             (stop->first - std::prev(stop)->first - 1) * c.block_frames < segment) {
        ++stop;
      }
      const int first = static_cast<int>(run->first * c.block_frames);
      const int last =
          static_cast<int>(std::min<std::int64_t>(c.frames, (std::prev(stop)->first + 1) * c.block_frames) - 1);
      MOTION_ASSIGN_OR_RETURN(const std::vector<Eigen::Vector3d> p, decode(c.clip, &*s, c.node, first, last));
      if (keep && cache_->blocks.size() >= kCachedBlocks) cache_->blocks.clear();
      for (auto b = run; b != stop; ++b) {
        const int from = static_cast<int>(b->first * c.block_frames);
        const auto begin = static_cast<std::size_t>(from - first);
        const std::size_t end = std::min(p.size(), begin + static_cast<std::size_t>(c.block_frames));
        ++cache_->blocks_decoded;
        // The stored box must hold what the block decodes to: a box edited smaller would hide rows.
        if (!library::box_holds(b->second, library::bound_points(p, begin, end, from))) {
          return damaged(s->binding.what + ": the box of node " + std::to_string(c.node) + " over frames " +
                         std::to_string(from) + ".." + std::to_string(from + static_cast<int>(end - begin) - 1) +
                         " does not hold its positions");
        }
        emit(c, name_index(), from, p, begin, end, out);
        if (keep) {
          cache_->blocks.emplace(key(b->first),
                                 std::vector<Eigen::Vector3d>(p.begin() + static_cast<std::ptrdiff_t>(begin),
                                                              p.begin() + static_cast<std::ptrdiff_t>(end)));
        }
      }
      run = stop;
    }
    return Status();
  }

  // The clip's index row must describe the stream its rows now hold.
  Status check_index_row(std::int64_t clip, const PartialStream& s) {
    Stmt r;
    MOTION_RETURN_IF_ERROR(
        prepare(db_, cache_, "SELECT frames, nodes, header FROM " + index_.table("boxclip") + " WHERE clip = ?1", &r));
    sqlite3_bind_int64(r.s, 1, clip);
    if (sqlite3_step(r.s) != SQLITE_ROW || sqlite3_column_int64(r.s, 0) != s.info.frames ||
        sqlite3_column_int64(r.s, 1) != s.info.skeleton.node_count() ||
        sqlite3_column_int64(r.s, 2) != library::header_hash(s.bytes.data(), s.info)) {
      return damaged(s.binding.what + ": its index row does not describe its stream");
    }
    return Status();
  }

  sqlite3* db_;
  std::string table_;
  sqlite3_value* joint_;
  const Bounds& b_;
  SearchCache* cache_;
  ClipStore& store_;
  BoxIndex index_;
};

}  // namespace

SearchCache::~SearchCache() {
  for (auto& [sql, stmt] : statements) sqlite3_finalize(stmt);
}

StatusOr<SearchResult> search(sqlite3* db, sqlite3_value* library, sqlite3_value* joint, const Bounds& bounds,
                              SearchCache* cache) {
  MOTION_ASSIGN_OR_RETURN(const std::string table, library_table_arg(db, library, kFn));
  const int type = sqlite3_value_type(joint);
  if (type != SQLITE_TEXT && type != SQLITE_INTEGER) {
    return bad(std::string("joint must be a joint name (TEXT) or a node index (INTEGER), not ") + sql_type_name(type));
  }
  if (bounds.empty) return SearchResult();
  if (cache->table != table || !cache->store) {
    for (auto& [sql, stmt] : cache->statements) sqlite3_finalize(stmt);
    cache->statements.clear();
    cache->table = table;
    cache->store = std::make_unique<ClipStore>(db, "main", table);
    cache->indexed.reset();
    cache->digest.reset();
    cache->blocks.clear();
    cache->names.clear();
  }
  Searcher s(db, table, joint, bounds, cache);
  return s.run();
}

}  // namespace motion::sql::search
