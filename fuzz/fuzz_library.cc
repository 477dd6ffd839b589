// libFuzzer target: the motion_library virtual table with corrupted shadow rows.
//
// Each input gets a fresh in-memory database holding one library table with
// a few clips (small synthetic streams of every codec, made once at start-up),
// then runs the input as a list of operations:
//
//   byte 0: the table's options (modulo 4: lossless SPBLF, IKBP default, FKBC step, DWT step);
//           bit 2: the table as made before the digest column (dropped, the connection reopened)
//   then, repeatedly, a clip byte (the clip an operation is about), an opcode byte and its argument bytes:
//     0  corrupt a <t>_chunk row's data: row, kind, position, value
//        (change a byte, truncate, append, overwrite, set NULL / an integer / text / fuzz
//        bytes; a header row's CRC repaired after the change when asked)
//     1  delete a <t>_chunk row
//     2  move a <t>_chunk row (id + delta, or to another clip's key)
//     3  set a <t>_clip column (frames, frame_time, codec, mode, levels, bytes, digest,
//        hash, name, id) to an integer, a real, text, a BLOB or NULL
//     4  read through the table: one of its queries with level / range / joint parameters
//     5  write through the table: UPDATE (name, user column, motion, rowid), DELETE,
//        INSERT of fuzz bytes as the motion
//     6  insert a fuzz row into <t>_chunk at a key of a clip's slot
//     7  rename the table and back
//     8  swap <t>_chunk rows between two clips: all, the header rows, the chunk heads, the
//        other chunk rows, one slot, or the rows of one chunk index
//     9  swap two clip rows' ids (each then names the other's stream rows), or their facts
//        (frames .. bytes and the digest), or copy one fact of one to the other
//    10  a checked read: `motion`, `clip`, `bvh` or `trajectory` with level / from_frame /
//        to_frame / joint, of one clip or all
//   and at the end every clip has a checked read of each column, whole, at level 1 and of a range.
//
// Checks: no crash, hang, leak or UB; every statement ends with a result code a
// virtual table may give for damaged data (fuzz_sqlite.h: acceptable_rc); and a
// checked read of a clip row that still holds one of the start-up clips (its
// `style` is that clip's token, k0, k1, ...; writes that give a row another
// stream clear it) either fails or gives exactly what the same read gives on an
// undamaged library of the start-up clips (docs/library.md, "What a read
// guarantees"): never another clip's data, never damaged bytes.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fuzz_sqlite.h"
#include "motion/codec.h"
#include "motion/synth.h"

namespace {

struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  bool empty() const { return n == 0; }
  std::uint8_t u8() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  std::int64_t i64(int bytes) {
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= std::uint64_t{u8()} << (8 * i);
    if (bytes < 8 && (v >> (8 * bytes - 1)) & 1) v |= ~std::uint64_t{0} << (8 * bytes);  // sign-extend
    return static_cast<std::int64_t>(v);
  }
  std::vector<std::uint8_t> bytes(std::size_t most) {
    std::size_t k = u8();
    if (k > most) k = most;
    if (k > n) k = n;
    std::vector<std::uint8_t> out(p, p + k);
    p += k;
    n -= k;
    return out;
  }
};

// The index of the start-up clip with the same facts as the first.
constexpr std::size_t kTwin = 7;

// The clips every input starts from: small streams of every codec.
const std::vector<std::vector<std::uint8_t>>& seed_streams() {
  static const std::vector<std::vector<std::uint8_t>> streams = [] {
    std::vector<std::vector<std::uint8_t>> out;
    const motion::Clip walk = motion::synth_clip(motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 16);
    const motion::Clip kick = motion::synth_clip(motion::SynthStyle::kBandai, motion::SynthAction::kKick, 12);
    auto add = [&](const motion::Clip& clip, motion::CodecId codec, motion::CodingMode mode, int segment, int levels) {
      motion::EncodeOptions o;
      o.codec = codec;
      o.mode = mode;
      o.step = 0.5;
      o.segment = segment;
      o.levels = levels;
      motion::StatusOr<std::vector<std::uint8_t>> s = motion::encode_clip(clip, o);
      if (s.ok()) out.push_back(std::move(s).value());
    };
    add(walk, motion::CodecId::kSpblf, motion::CodingMode::kLossless, 8, -1);
    add(kick, motion::CodecId::kIkbp, motion::CodingMode::kMaxError, 8, -1);
    add(walk, motion::CodecId::kFkbc, motion::CodingMode::kStep, 8, 2);
    add(kick, motion::CodecId::kDwt, motion::CodingMode::kStep, 4, 1);
    add(walk, motion::CodecId::kIbkf, motion::CodingMode::kStep, 12, -1);
    // Two more with chunk heads (lossy IKBP), whose head rows can be swapped; short (IK decodes cost).
    add(motion::synth_clip(motion::SynthStyle::kCmu, motion::SynthAction::kDance, 6), motion::CodecId::kIkbp,
        motion::CodingMode::kStep, 3, -1);
    add(motion::synth_clip(motion::SynthStyle::kBandai, motion::SynthAction::kWalk, 6), motion::CodecId::kIkbp,
        motion::CodingMode::kStep, 2, -1);
    // The twin (kTwin): the walk with one value changed, the same facts (frames .. bytes) as the first clip.
    for (std::size_t k = 0; k < walk.values.size() && out.size() == kTwin; ++k) {
      motion::Clip other = walk;
      other.values[k] += 1e-6;
      motion::EncodeOptions o;
      o.codec = motion::CodecId::kSpblf;
      o.mode = motion::CodingMode::kLossless;
      o.segment = 8;
      motion::StatusOr<std::vector<std::uint8_t>> s = motion::encode_clip(other, o);
      if (s.ok() && s->size() == out[0].size() && *s != out[0]) out.push_back(std::move(s).value());
    }
    MOTION_FUZZ_CHECK(out.size() == kTwin + 1, "the start-up clips did not encode");
    return out;
  }();
  return streams;
}

const char* const kTableOptions[] = {
    "'{\"codec\":\"spblf\",\"lossless\":true,\"segment\":8}'",
    "'{\"segment\":16}'",
    "'{\"codec\":\"fkbc\",\"step\":0.5,\"levels\":2,\"segment\":8}'",
    "'{\"codec\":\"dwt\",\"step\":1,\"levels\":1,\"segment\":4}'",
};

// ?1 rowid, ?2 level, ?3 from, ?4 to, ?5 joint (index or name), ?6 name, ?7 hash.
const char* const kQueries[] = {
    "SELECT name, style, frames, frame_time, codec, mode, levels, bytes, hash FROM lib",
    "SELECT length(motion) FROM lib WHERE rowid = ?1",
    "SELECT bvh FROM lib WHERE rowid = ?1 AND level = ?2 AND from_frame = ?3 AND to_frame = ?4",
    "SELECT length(clip), motion_frames(clip) FROM lib WHERE level = ?2",
    "SELECT trajectory FROM lib WHERE rowid = ?1 AND joint = ?5 AND from_frame = ?3",
    "SELECT bvh, trajectory FROM lib WHERE name = ?6 AND joint = ?5 AND to_frame = ?4",
    "SELECT name, length(clip) FROM lib WHERE hash = ?7 AND from_frame = ?3 AND to_frame = ?4",
    "SELECT motion_info(motion) FROM lib ORDER BY rowid",
    "SELECT count(*) FROM lib, motion_joints(lib.motion)",
    "SELECT length(clip) FROM lib WHERE rowid = ?1 AND from_frame = ?3 AND level = ?2",
};
constexpr std::size_t kQueryCount = sizeof(kQueries) / sizeof(kQueries[0]);

const char* const kClipColumns[] = {"frames", "frame_time", "codec", "mode", "levels",
                                    "bytes",  "digest",     "hash",  "name", "id"};
constexpr std::size_t kClipColumnCount = sizeof(kClipColumns) / sizeof(kClipColumns[0]);

// The token of start-up clip i: its `style` in both libraries.
std::string token(std::size_t i) { return "k" + std::to_string(i); }

// A column's value, type first: what a checked read compares.
std::string column_value(sqlite3_stmt* s, int i) {
  const int type = sqlite3_column_type(s, i);
  const void* p = type == SQLITE_BLOB ? sqlite3_column_blob(s, i) : sqlite3_column_text(s, i);
  return std::string(1, static_cast<char>('0' + type)) +
         std::string(static_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(s, i)));
}

// The start-up clips in an undamaged library on a connection of their own,
// and its answers to checked reads (made once each).
class Reference {
 public:
  static Reference& get() {
    static Reference r;
    return r;
  }
  // The answer of the undamaged library to "SELECT <column> FROM lib" for the
  // clip of `token` with the parameter constraints `where`: nullopt when it fails.
  const std::optional<std::string>& answer(const std::string& tok, const std::string& column,
                                           const std::string& where) {
    const std::string sql =
        "SELECT " + column + " FROM lib WHERE style = '" + tok + "'" + (where.empty() ? "" : " AND " + where);
    auto it = answers_.find(sql);
    if (it != answers_.end()) return it->second;
    std::optional<std::string> out;
    sqlite3_stmt* s = nullptr;
    MOTION_FUZZ_CHECK(sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) == SQLITE_OK, sqlite3_errmsg(db_));
    if (sqlite3_step(s) == SQLITE_ROW) {
      out = column_value(s, 0);
      if (sqlite3_step(s) != SQLITE_DONE) out.reset();
    }
    sqlite3_finalize(s);
    if (answers_.size() >= kMaxAnswers) answers_.clear();  // a bound on the memory of long runs
    return answers_.emplace(sql, std::move(out)).first->second;
  }

 private:
  Reference() : db_(motion_fuzz::open_motion_db()) {
    sqlite3_limit(db_, SQLITE_LIMIT_LENGTH, 1 << 20);
    MOTION_FUZZ_CHECK(sqlite3_exec(db_, "CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, style TEXT)", nullptr,
                                   nullptr, nullptr) == SQLITE_OK,
                      sqlite3_errmsg(db_));
    for (std::size_t i = 0; i < seed_streams().size(); ++i) {
      sqlite3_stmt* s = nullptr;
      MOTION_FUZZ_CHECK(sqlite3_prepare_v2(db_, "INSERT INTO lib(name, style, motion) VALUES (?1, ?1, ?2)", -1, &s,
                                           nullptr) == SQLITE_OK,
                        sqlite3_errmsg(db_));
      const std::string t = token(i);
      sqlite3_bind_text(s, 1, t.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_blob(s, 2, seed_streams()[i].data(), static_cast<int>(seed_streams()[i].size()), SQLITE_STATIC);
      MOTION_FUZZ_CHECK(sqlite3_step(s) == SQLITE_DONE, sqlite3_errmsg(db_));
      sqlite3_finalize(s);
    }
  }
  static constexpr std::size_t kMaxAnswers = 4096;
  sqlite3* db_;
  std::map<std::string, std::optional<std::string>> answers_;
};

class Session {
 public:
  explicit Session(sqlite3* db) : db_(db) {}

  // Runs `sql` with ?1.. bound by `bind`; every row read.
  // Runs `sql` with ?1.. bound by `bind`; every row read. Returns the final result code.
  template <typename Bind>
  int run(const char* sql, Bind&& bind) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql, -1, &s, nullptr) != SQLITE_OK) {
      // A renamed-away table or a refused plan: fine, but only for those reasons.
      MOTION_FUZZ_CHECK(motion_fuzz::acceptable_rc(sqlite3_errcode(db_)), sqlite3_errmsg(db_));
      return sqlite3_errcode(db_);
    }
    bind(s);
    const int rc = motion_fuzz::drain(db_, s);
    sqlite3_finalize(s);
    return rc;
  }
  int run(const char* sql) {
    return run(sql, [](sqlite3_stmt*) {});
  }
  int run(const std::string& sql) { return run(sql.c_str()); }

  // A checked read (opcode 10): `sql` selects `style` and one column of the
  // clips; each row whose style is a start-up clip's token must hold what the
  // undamaged library gives for that clip, `column` and `where`.
  void checked(const std::string& sql, const std::string& column, const std::string& where) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
      MOTION_FUZZ_CHECK(motion_fuzz::acceptable_rc(sqlite3_errcode(db_)), sqlite3_errmsg(db_));
      return;
    }
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
      const unsigned char* style = sqlite3_column_text(s, 0);
      const std::string tok = style ? reinterpret_cast<const char*>(style) : "";
      std::size_t index = 0;
      while (index < seed_streams().size() && token(index) != tok) ++index;
      if (index == seed_streams().size()) continue;
      const std::string got = column_value(s, 1);
      const std::optional<std::string>& want = Reference::get().answer(tok, column, where);
      if (!want || *want != got) {
        std::fprintf(stderr, "clip %s: %s\n  gave %zu bytes without an error; the undamaged library %s\n", tok.c_str(),
                     sql.c_str(), got.size(),
                     want ? ("gives " + std::to_string(want->size()) + " other bytes").c_str() : "fails");
        std::abort();
      }
    }
    MOTION_FUZZ_CHECK(motion_fuzz::acceptable_rc(rc), sqlite3_errmsg(db_));
    sqlite3_finalize(s);
  }

  std::vector<std::int64_t> ids(const char* sql) {
    std::vector<std::int64_t> out;
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql, -1, &s, nullptr) != SQLITE_OK) return out;
    while (sqlite3_step(s) == SQLITE_ROW) out.push_back(sqlite3_column_int64(s, 0));
    sqlite3_finalize(s);
    return out;
  }

 private:
  sqlite3* db_;
};

void bind_value(sqlite3_stmt* s, int i, Reader& in) {
  switch (in.u8() % 6) {
    case 0: sqlite3_bind_null(s, i); break;
    case 1: sqlite3_bind_int64(s, i, in.i64(2)); break;
    case 2: sqlite3_bind_int64(s, i, in.i64(8)); break;
    case 3: sqlite3_bind_double(s, i, static_cast<double>(in.i64(2)) / 4.0); break;
    case 4: {
      const std::vector<std::uint8_t> b = in.bytes(64);
      sqlite3_bind_blob(s, i, b.data(), static_cast<int>(b.size()), SQLITE_TRANSIENT);
      break;
    }
    default: {
      const std::vector<std::uint8_t> b = in.bytes(64);
      sqlite3_bind_text(s, i, reinterpret_cast<const char*>(b.data()), static_cast<int>(b.size()), SQLITE_TRANSIENT);
    }
  }
}

// A clip id no clip of an input has (ids come from 1 .. 2^32 - 1; rowid writes may take it: then a swap fails).
constexpr std::int64_t kSpareClip = 4294967294;

// Opcode 8: the rows of clips a and b that one selector picks change places.
void swap_rows(Session& db, Reader& in, std::int64_t a, std::int64_t b) {
  std::string rows;
  switch (in.u8() % 6) {
    case 0: rows = "1"; break;
    case 1: rows = "(id >> 58) = 0"; break;   // the headers
    case 2: rows = "(id >> 58) = 1"; break;   // the chunk heads
    case 3: rows = "(id >> 58) >= 2"; break;  // the other chunk rows
    case 4: rows = "(id >> 58) = " + std::to_string(in.u8() % 32); break;
    default: rows = "(id & 67108863) = " + std::to_string(in.u8() % 8); break;
  }
  const std::string sql =
      "UPDATE lib_chunk SET id = id + ((?2 - ?1) << 26) WHERE ((id >> 26) & 4294967295) = ?1 AND (" + rows + ")";
  for (const auto& [from, to] : {std::pair(a, kSpareClip), std::pair(b, a), std::pair(kSpareClip, b)}) {
    db.run(sql.c_str(), [&, from = from, to = to](sqlite3_stmt* s) {
      sqlite3_bind_int64(s, 1, from);
      sqlite3_bind_int64(s, 2, to);
    });
  }
}

// Opcode 9: clip rows a and b swap ids, or swap their facts and digest, or a gets one fact of b.
// A clip row's facts and digest say which stream it holds, so its token moves with them
// (the read must then give the other clip's data), and a row given one of another row's
// facts loses its token where that fact alone could make it claim the other's stream
// (the digest; any fact in a table without the digest, which checks the facts alone).
void swap_clip_rows(sqlite3* c, Session& db, Reader& in, std::int64_t a, std::int64_t b, bool old_format) {
  const std::uint8_t how = in.u8() % 3;
  if (how == 0) {
    for (const auto& [from, to] : {std::pair(a, kSpareClip), std::pair(b, a), std::pair(kSpareClip, b)}) {
      db.run("UPDATE lib_clip SET id = ?2 WHERE id = ?1", [&, from = from, to = to](sqlite3_stmt* s) {
        sqlite3_bind_int64(s, 1, from);
        sqlite3_bind_int64(s, 2, to);
      });
    }
    return;
  }
  // The claiming columns of clip rows a and b (kClipColumns 0 .. 5, the digest, the token), read before either changes.
  std::vector<std::string> columns(kClipColumns, kClipColumns + 6);
  if (!old_format) columns.emplace_back("digest");
  const std::size_t facts = columns.size();
  columns.emplace_back("c0");
  std::string list;
  for (const std::string& col : columns) list += (list.empty() ? "" : ", ") + col;
  std::vector<sqlite3_value*> values[2];
  for (int k = 0; k < 2; ++k) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(c, ("SELECT " + list + " FROM lib_clip WHERE id = ?1").c_str(), -1, &s, nullptr) !=
        SQLITE_OK) {
      return;  // a table renamed away
    }
    sqlite3_bind_int64(s, 1, k == 0 ? a : b);
    if (sqlite3_step(s) == SQLITE_ROW) {
      for (std::size_t i = 0; i < columns.size(); ++i) {
        values[k].push_back(sqlite3_value_dup(sqlite3_column_value(s, static_cast<int>(i))));
      }
    }
    sqlite3_finalize(s);
  }
  const auto set = [&](std::int64_t id, const std::string& column, sqlite3_value* v) {
    db.run(("UPDATE lib_clip SET " + column + " = ?2 WHERE id = ?1").c_str(), [&](sqlite3_stmt* s) {
      sqlite3_bind_int64(s, 1, id);
      if (v) {
        sqlite3_bind_value(s, 2, v);
      } else {
        sqlite3_bind_null(s, 2);
      }
    });
  };
  if (values[0].size() == columns.size() && values[1].size() == columns.size()) {
    if (how == 1) {
      for (std::size_t i = 0; i < columns.size(); ++i) {
        set(a, columns[i], values[1][i]);
        set(b, columns[i], values[0][i]);
      }
    } else {
      const std::size_t i = in.u8() % facts;
      set(a, columns[i], values[1][i]);
      if (old_format || columns[i] == "digest") set(a, "c0", nullptr);
    }
  }
  for (auto& v : values) {
    for (sqlite3_value* x : v) sqlite3_value_free(x);
  }
}

// Opcode 10 (and the final reads): a checked read of `column` with the
// parameters the bits of `params` pick (level, from_frame, to_frame, joint;
// bit 4: of clip row `clip` alone).
void checked_read(Session& db, const char* column, std::uint8_t params, Reader& in, std::int64_t clip) {
  static const char* const kJoints[] = {"0", "3", "'Head'", "'Head_end'", "'Hips'", "'LeftToeBase_end'", "'Toes_L'"};
  std::string where;
  const auto add = [&](const std::string& w) { where += (where.empty() ? "" : " AND ") + w; };
  if (params & 1) add("level = " + std::to_string(in.u8() % 4));
  if (params & 2) add("from_frame = " + std::to_string(in.u8() % 18));
  if (params & 4) add("to_frame = " + std::to_string(in.u8() % 18));
  if ((params & 8) || std::strcmp(column, "trajectory") == 0) add(std::string("joint = ") + kJoints[in.u8() % 7]);
  std::string sql = std::string("SELECT style, ") + column + " FROM lib";
  std::string filter = where;
  if (params & 16) filter = "rowid = " + std::to_string(clip) + (where.empty() ? "" : " AND " + where);
  if (!filter.empty()) sql += " WHERE " + filter;
  db.checked(sql, column, where);
}

const char* const kReadColumns[] = {"motion", "clip", "bvh", "trajectory"};

std::vector<std::uint8_t> row_data(sqlite3* c, std::int64_t id) {
  std::vector<std::uint8_t> out;
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(c, "SELECT data FROM lib_chunk WHERE id = ?1", -1, &s, nullptr) != SQLITE_OK) return out;
  sqlite3_bind_int64(s, 1, id);
  if (sqlite3_step(s) == SQLITE_ROW) {
    const auto* b = static_cast<const std::uint8_t*>(sqlite3_column_blob(s, 0));
    out.assign(b, b + sqlite3_column_bytes(s, 0));
  }
  sqlite3_finalize(s);
  return out;
}

void corrupt_chunk(sqlite3* c, Session& db, Reader& in, const std::vector<std::int64_t>& rows) {
  if (rows.empty()) return;
  const std::int64_t id = rows[in.u8() % rows.size()];
  const std::uint8_t kind_byte = in.u8();
  const int kind = kind_byte % 8;
  const bool repair = (kind_byte & 8) != 0;  // a header row: repair its CRC after the change
  const std::size_t pos = static_cast<std::size_t>(in.i64(2) & 0x7FFF);
  const std::uint8_t value = in.u8();
  auto bind_id = [&](sqlite3_stmt* s) { sqlite3_bind_int64(s, 1, id); };
  switch (kind) {
    case 3: db.run("UPDATE lib_chunk SET data = NULL WHERE id = ?1", bind_id); return;
    case 4:
      db.run("UPDATE lib_chunk SET data = ?2 WHERE id = ?1", [&](sqlite3_stmt* s) {
        bind_id(s);
        sqlite3_bind_int64(s, 2, static_cast<std::int64_t>(pos) - 100);
      });
      return;
    case 5: db.run("UPDATE lib_chunk SET data = CAST(data AS TEXT) WHERE id = ?1", bind_id); return;
    default: break;
  }
  std::vector<std::uint8_t> d = row_data(c, id);
  switch (kind) {
    case 0:  // change one byte
      if (!d.empty()) d[pos % d.size()] ^= value == 0 ? 1 : value;
      break;
    case 1:  // truncate
      d.resize(pos % (d.size() + 1));
      break;
    case 2: {  // append
      const std::vector<std::uint8_t> b = in.bytes(64);
      d.insert(d.end(), b.begin(), b.end());
      break;
    }
    case 6: {  // overwrite a run of bytes
      const std::vector<std::uint8_t> b = in.bytes(32);
      for (std::size_t i = 0; i < b.size() && !d.empty(); ++i) d[(pos + i) % d.size()] = b[i];
      break;
    }
    default:  // replace with fuzz bytes
      d = in.bytes(255);
  }
  if (repair) motion_fuzz::repair_checksums(&d);
  db.run("UPDATE lib_chunk SET data = ?2 WHERE id = ?1", [&](sqlite3_stmt* s) {
    bind_id(s);
    sqlite3_bind_blob(s, 2, d.data(), static_cast<int>(d.size()), SQLITE_TRANSIENT);
  });
}

// A new in-memory connection holding the database of `c`, which is closed: the
// library is connected afresh (and finds its clip table's columns again).
sqlite3* reopen(sqlite3* c) {
  sqlite3_int64 size = 0;
  unsigned char* image = sqlite3_serialize(c, "main", &size, 0);
  MOTION_FUZZ_CHECK(image != nullptr, "sqlite3_serialize");
  MOTION_FUZZ_CHECK(sqlite3_close(c) == SQLITE_OK, "a statement left open");
  sqlite3* fresh = motion_fuzz::open_motion_db();
  sqlite3_limit(fresh, SQLITE_LIMIT_LENGTH, 1 << 20);
  MOTION_FUZZ_CHECK(sqlite3_deserialize(fresh, "main", image, size, size,
                                        SQLITE_DESERIALIZE_FREEONCLOSE | SQLITE_DESERIALIZE_RESIZEABLE) == SQLITE_OK,
                    sqlite3_errmsg(fresh));
  return fresh;
}

void one_input(sqlite3*& c, Reader& in) {
  const std::uint8_t table = in.u8();
  // Bit 2: a table as made before the digest column (docs/library.md), which checks the
  // facts alone: without the twin, whose facts are those of clip 0.
  const bool old_format = (table & 4) != 0;
  Session db(c);
  const std::string create =
      std::string("CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, style TEXT, options=") +
      kTableOptions[table % 4] + ")";
  db.run(create.c_str());
  for (std::size_t i = 0; i < seed_streams().size(); ++i) {
    if (old_format && i == kTwin) continue;
    const std::vector<std::uint8_t>& s = seed_streams()[i];
    const std::string t = token(i);
    db.run("INSERT INTO lib(name, style, motion) VALUES ('c' || ?2, ?2, ?1)", [&](sqlite3_stmt* st) {
      sqlite3_bind_blob(st, 1, s.data(), static_cast<int>(s.size()), SQLITE_STATIC);
      sqlite3_bind_text(st, 2, t.c_str(), -1, SQLITE_TRANSIENT);
    });
  }
  if (old_format) {
    db.run("ALTER TABLE lib_clip DROP COLUMN digest");
    c = reopen(c);
    db = Session(c);
  }
  for (int ops = 0; !in.empty() && ops < 16; ++ops) {
    const std::vector<std::int64_t> rows = db.ids("SELECT id FROM lib_chunk ORDER BY id");
    const std::vector<std::int64_t> clips = db.ids("SELECT id FROM lib_clip ORDER BY id");
    const std::int64_t clip = clips.empty() ? 1 : clips[in.u8() % clips.size()];
    switch (in.u8() % 11) {
      case 0: corrupt_chunk(c, db, in, rows); break;
      case 1:
        if (!rows.empty()) {
          const std::int64_t id = rows[in.u8() % rows.size()];
          db.run("DELETE FROM lib_chunk WHERE id = ?1", [&](sqlite3_stmt* s) { sqlite3_bind_int64(s, 1, id); });
        }
        break;
      case 2:
        if (!rows.empty()) {
          const std::int64_t id = rows[in.u8() % rows.size()];
          const std::int64_t delta = in.u8() & 1 ? in.i64(1) : in.i64(8);
          db.run("UPDATE lib_chunk SET id = id + ?2 WHERE id = ?1", [&](sqlite3_stmt* s) {
            sqlite3_bind_int64(s, 1, id);
            sqlite3_bind_int64(s, 2, delta);
          });
        }
        break;
      case 3: {
        const std::string sql =
            std::string("UPDATE lib_clip SET ") + kClipColumns[in.u8() % kClipColumnCount] + " = ?2 WHERE id = ?1";
        db.run(sql.c_str(), [&](sqlite3_stmt* s) {
          sqlite3_bind_int64(s, 1, clip);
          bind_value(s, 2, in);
        });
        break;
      }
      case 4: {
        const char* sql = kQueries[in.u8() % kQueryCount];
        db.run(sql, [&](sqlite3_stmt* s) {
          const int n = sqlite3_bind_parameter_count(s);
          if (n >= 1) sqlite3_bind_int64(s, 1, clip);
          for (int i = 2; i <= n; ++i) {
            if (in.u8() & 1) bind_value(s, i, in);
            else sqlite3_bind_int(s, i, static_cast<int>(in.i64(1)));
          }
        });
        break;
      }
      case 5: {
        // A style written here is never a start-up clip's token ('u...').
        static const char* const kWrites[] = {
            "UPDATE lib SET style = 'u' || ?2 WHERE rowid = ?1",
            "UPDATE lib SET name = ?2 WHERE rowid = ?1",
            "UPDATE lib SET motion = (SELECT motion FROM lib WHERE rowid = ?2) WHERE rowid = ?1",
            "UPDATE lib SET rowid = ?2 WHERE rowid = ?1",
            "DELETE FROM lib WHERE rowid = ?1",
            "INSERT INTO lib(name, motion) VALUES ('n' || ?1, ?2)",
            "UPDATE lib SET motion = ?2 WHERE rowid = ?1",
            "UPDATE lib SET frames = ?2, hash = ?2 WHERE rowid = ?1",
        };
        const std::size_t which = in.u8() % 8;
        const int rc = db.run(kWrites[which], [&](sqlite3_stmt* s) {
          sqlite3_bind_int64(s, 1, clip);
          if (which == 5 || which == 6) {
            std::vector<std::uint8_t> b = in.bytes(255);
            if (b.empty() && !seed_streams().empty()) b = seed_streams()[in.u8() % seed_streams().size()];
            if (in.u8() & 1) motion_fuzz::repair_checksums(&b);
            sqlite3_bind_blob(s, 2, b.data(), static_cast<int>(b.size()), SQLITE_TRANSIENT);
          } else {
            bind_value(s, 2, in);
          }
        });
        // The clip now holds another stream: its row no longer names a start-up clip.
        if ((which == 2 || which == 6) && rc == SQLITE_DONE) {
          db.run("UPDATE lib_clip SET c0 = NULL WHERE id = ?1",
                 [&](sqlite3_stmt* s) { sqlite3_bind_int64(s, 1, clip); });
        }
        break;
      }
      case 6: {
        const int slot = in.u8() % 32;
        const std::int64_t index = in.u8();
        const std::vector<std::uint8_t> b = in.bytes(255);
        db.run("INSERT OR REPLACE INTO lib_chunk(id, data) VALUES ((?1 << 58) | (?2 << 26) | ?3, ?4)",
               [&](sqlite3_stmt* s) {
                 sqlite3_bind_int(s, 1, slot);
                 sqlite3_bind_int64(s, 2, clip);
                 sqlite3_bind_int64(s, 3, index);
                 sqlite3_bind_blob(s, 4, b.data(), static_cast<int>(b.size()), SQLITE_TRANSIENT);
               });
        break;
      }
      case 7:
        db.run("ALTER TABLE lib RENAME TO lib2");
        db.run("SELECT name, frames, length(bvh) FROM lib2");
        db.run("ALTER TABLE lib2 RENAME TO lib");
        break;
      case 8: {
        const std::int64_t other = clips.empty() ? 2 : clips[in.u8() % clips.size()];
        if (other != clip) swap_rows(db, in, clip, other);
        break;
      }
      case 9: {
        const std::int64_t other = clips.empty() ? 2 : clips[in.u8() % clips.size()];
        if (other != clip) swap_clip_rows(c, db, in, clip, other, old_format);
        break;
      }
      default: {
        const char* column = kReadColumns[in.u8() % 4];
        checked_read(db, column, in.u8(), in, clip);
      }
    }
  }
  // Every clip read once more, checked: each column whole; bvh and trajectory at level 1
  // over frames 2..13, clip over frames 3..11 (a range is encoded again: once is enough).
  static const std::uint8_t kWhole[] = {2};                 // joint 'Head'
  static const std::uint8_t kLevelRange[] = {1, 2, 13, 3};  // level 1, frames 2..13, joint 'Head_end'
  static const std::uint8_t kRange[] = {3, 11};             // frames 3..11
  for (const char* column : kReadColumns) {
    Reader whole{kWhole, sizeof kWhole};
    checked_read(db, column, 0, whole, 0);
  }
  for (const char* column : {"bvh", "trajectory"}) {
    Reader level_range{kLevelRange, sizeof kLevelRange};
    checked_read(db, column, 1 | 2 | 4, level_range, 0);
  }
  Reader range{kRange, sizeof kRange};
  checked_read(db, "clip", 2 | 4, range, 0);
  db.run("DROP TABLE lib");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)seed_streams();
  sqlite3* c = motion_fuzz::open_motion_db();
  sqlite3_limit(c, SQLITE_LIMIT_LENGTH, 1 << 20);
  Reader in{data, size};
  one_input(c, in);
  MOTION_FUZZ_CHECK(sqlite3_close(c) == SQLITE_OK, "a statement left open");
  return 0;
}
