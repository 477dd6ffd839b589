// libFuzzer target: the motion_library virtual table with corrupted shadow rows.
//
// Each input gets a fresh in-memory database holding one library table with
// a few clips (small synthetic streams of every codec, made once at start-up),
// then runs the input as a list of operations:
//
//   byte 0: the table's options (modulo 4: lossless SPBLF, IKBP default, FKBC step, DWT step)
//   then, repeatedly, an opcode byte and its argument bytes:
//     0  corrupt a <t>_chunk row's data: row, kind, position, value
//        (change a byte, truncate, append, overwrite, set NULL / an integer / text / fuzz
//        bytes; a header row's CRC repaired after the change when asked)
//     1  delete a <t>_chunk row
//     2  move a <t>_chunk row (id + delta, or to another clip's key)
//     3  set a <t>_clip column (frames, frame_time, codec, mode, levels, bytes, hash,
//        name, id) to an integer, a real, text or NULL
//     4  read through the table: one of its queries with level / range / joint parameters
//     5  write through the table: UPDATE (name, user column, motion, rowid), DELETE,
//        INSERT of fuzz bytes as the motion
//     6  insert a fuzz row into <t>_chunk at a key of a clip's slot
//     7  rename the table and back
//   and at the end every clip is read once at level 0 and 1 (motion, clip, bvh, trajectory).
//
// Checks: no crash, hang, leak or UB; every statement ends with a result code a
// virtual table may give for damaged data (fuzz_sqlite.h: acceptable_rc).
#include <cstdint>
#include <cstring>
#include <string>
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
    MOTION_FUZZ_CHECK(out.size() >= 4, "the start-up clips did not encode");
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

const char* const kClipColumns[] = {"frames", "frame_time", "codec", "mode", "levels", "bytes", "hash", "name", "id"};

class Session {
 public:
  explicit Session(sqlite3* db) : db_(db) {}

  // Runs `sql` with ?1.. bound by `bind`; every row read.
  template <typename Bind>
  void run(const char* sql, Bind&& bind) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql, -1, &s, nullptr) != SQLITE_OK) {
      // A renamed-away table or a refused plan: fine, but only for those reasons.
      MOTION_FUZZ_CHECK(motion_fuzz::acceptable_rc(sqlite3_errcode(db_)), sqlite3_errmsg(db_));
      return;
    }
    bind(s);
    motion_fuzz::drain(db_, s);
    sqlite3_finalize(s);
  }
  void run(const char* sql) {
    run(sql, [](sqlite3_stmt*) {});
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
  switch (in.u8() % 5) {
    case 0: sqlite3_bind_null(s, i); break;
    case 1: sqlite3_bind_int64(s, i, in.i64(2)); break;
    case 2: sqlite3_bind_int64(s, i, in.i64(8)); break;
    case 3: sqlite3_bind_double(s, i, static_cast<double>(in.i64(2)) / 4.0); break;
    default: {
      const std::vector<std::uint8_t> b = in.bytes(64);
      sqlite3_bind_text(s, i, reinterpret_cast<const char*>(b.data()), static_cast<int>(b.size()), SQLITE_TRANSIENT);
    }
  }
}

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

void one_input(sqlite3* c, Reader& in) {
  Session db(c);
  const std::string create =
      std::string("CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, style TEXT, options=") +
      kTableOptions[in.u8() % 4] + ")";
  db.run(create.c_str());
  for (const std::vector<std::uint8_t>& s : seed_streams()) {
    db.run("INSERT INTO lib(name, style, motion) VALUES ('c' || (SELECT count(*) FROM lib), 'x', ?1)",
           [&](sqlite3_stmt* st) { sqlite3_bind_blob(st, 1, s.data(), static_cast<int>(s.size()), SQLITE_STATIC); });
  }
  for (int ops = 0; !in.empty() && ops < 16; ++ops) {
    const std::vector<std::int64_t> rows = db.ids("SELECT id FROM lib_chunk ORDER BY id");
    const std::vector<std::int64_t> clips = db.ids("SELECT id FROM lib_clip ORDER BY id");
    const std::int64_t clip = clips.empty() ? 1 : clips[in.u8() % clips.size()];
    switch (in.u8() % 8) {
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
        const std::string sql = std::string("UPDATE lib_clip SET ") + kClipColumns[in.u8() % 9] + " = ?2 WHERE id = ?1";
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
        static const char* const kWrites[] = {
            "UPDATE lib SET style = ?2 WHERE rowid = ?1",
            "UPDATE lib SET name = ?2 WHERE rowid = ?1",
            "UPDATE lib SET motion = (SELECT motion FROM lib WHERE rowid = ?2) WHERE rowid = ?1",
            "UPDATE lib SET rowid = ?2 WHERE rowid = ?1",
            "DELETE FROM lib WHERE rowid = ?1",
            "INSERT INTO lib(name, motion) VALUES ('n' || ?1, ?2)",
            "UPDATE lib SET motion = ?2 WHERE rowid = ?1",
            "UPDATE lib SET frames = ?2, hash = ?2 WHERE rowid = ?1",
        };
        const std::size_t which = in.u8() % 8;
        db.run(kWrites[which], [&](sqlite3_stmt* s) {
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
      default:
        db.run("ALTER TABLE lib RENAME TO lib2");
        db.run("SELECT name, frames, length(bvh) FROM lib2");
        db.run("ALTER TABLE lib2 RENAME TO lib");
    }
  }
  // Every clip read once more, whole and at level 1.
  db.run("SELECT name, length(motion), length(clip), length(bvh), trajectory FROM lib WHERE joint = 0");
  db.run("SELECT name, length(clip), length(bvh) FROM lib WHERE level = 1 AND from_frame = 2");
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
