// What a motion_library read guarantees over damaged shadow rows
// (docs/library.md, "What a read guarantees"): every read either gives exactly
// the clip's own data or fails with an error naming the clip (and, for damaged
// bytes, the stream offset). Rows are damaged by hand, as a hostile or broken
// writer could: bytes changed, rows swapped between clips, clip-row facts edited.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "library_test_db.h"
#include "motion/bvh.h"
#include "motion/codec.h"
#include "motion/synth.h"
#include "stream/stream_header.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using motion_test::Bytes;
using motion_test::Db;
using motion_test::Param;

// The clips of the test library: one per kind of stream layout.
const motion_test::SynthRecipe kClips[] = {
    {"spblf", motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 40,
     R"({"codec":"spblf","lossless":true,"segment":16})"},
    // Lossy IKBP: chunks split into a head row (the tips) and a body row.
    {"ikbp", motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 40,
     R"({"codec":"ikbp","max_error":0.05,"segment":16})"},
    {"fkbc", motion::SynthStyle::kBandai, motion::SynthAction::kKick, 40,
     R"({"codec":"fkbc","step":0.5,"levels":2,"segment":16})"},
    {"dwt", motion::SynthStyle::kBandai, motion::SynthAction::kDance, 40, R"({"codec":"dwt","step":0.5,"segment":16})"},
    // A second clip with chunk heads: head rows can be swapped between the two.
    {"ikbp2", motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 44,
     R"({"codec":"ikbp","max_error":0.05,"segment":16})"},
};

// Two streams with the same facts (frames, frame time, codec, mode, levels,
// bytes) but other motion: the walk, and the walk with one value changed (the
// first change that keeps the stream's size). Segments of 20: not the clip
// "spblf" (the same walk, in segments of 16).
const std::pair<Bytes, Bytes>& twin_streams() {
  static const std::pair<Bytes, Bytes> twins = [] {
    motion::EncodeOptions o;
    o.codec = motion::CodecId::kSpblf;
    o.mode = motion::CodingMode::kLossless;
    o.segment = 20;
    const motion::Clip walk = motion::synth_clip(motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 40);
    const Bytes a = motion_test::encode_ok(walk, o);
    for (std::size_t k = 0; k < walk.values.size(); ++k) {
      motion::Clip other = walk;
      other.values[k] += 1e-6;
      const Bytes b = motion_test::encode_ok(other, o);
      if (b.size() == a.size() && b != a) return std::pair<Bytes, Bytes>(a, b);
    }
    ADD_FAILURE() << "no twin of the same size";
    return std::pair<Bytes, Bytes>();
  }();
  return twins;
}

// Every clip of the test library: kClips, then the twins.
std::vector<std::string> clip_names() {
  std::vector<std::string> out;
  for (const motion_test::SynthRecipe& c : kClips) out.push_back(c.name);
  out.push_back("twin_a");
  out.push_back("twin_b");
  return out;
}

// A library file of kClips (made once per process), inserted as stream BLOBs.
const std::string& library_file() {
  static const std::string path = [] {
    const std::string p = motion_test::temp_db("integrity");
    Db db(p);
    EXPECT_EQ(db.exec("CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, style TEXT)"), "");
    for (const motion_test::SynthRecipe& c : kClips) {
      std::string error;
      db.rows("INSERT INTO lib(name, style, motion) VALUES(?1, 'x', motion_encode(?2, ?3))",
              {c.name, c.bvh(), c.options}, nullptr, &error);
      EXPECT_EQ(error, "") << c.name;
    }
    const std::pair<const char*, const Bytes*> twins[] = {{"twin_a", &twin_streams().first},
                                                          {"twin_b", &twin_streams().second}};
    for (const auto& [name, stream] : twins) {
      std::string error;
      db.rows("INSERT INTO lib(name, style, motion) VALUES(?1, 'x', ?2)", {name}, stream, &error);
      EXPECT_EQ(error, "") << name;
    }
    return p;
  }();
  return path;
}

std::string copy_of_library(const std::string& name) {
  const std::string copy = motion_test::temp_db(name);
  fs::copy_file(library_file(), copy, fs::copy_options::overwrite_existing);
  return copy;
}

// Every read of clip `name`: each column whole, over ranges, at a level, for joints.
std::vector<std::string> reads(const std::string& name) {
  const std::string at = " FROM lib WHERE name = '" + name + "'";
  return {
      "SELECT motion" + at,
      "SELECT clip" + at,
      "SELECT clip" + at + " AND level = 1",
      "SELECT clip" + at + " AND from_frame = 5 AND to_frame = 20",
      "SELECT clip" + at + " AND level = 1 AND from_frame = 20",
      "SELECT bvh" + at,
      "SELECT bvh" + at + " AND from_frame = 5 AND to_frame = 20",
      "SELECT bvh" + at + " AND level = 2",
      "SELECT trajectory" + at + " AND joint = 'Head'",
      "SELECT trajectory" + at + " AND joint = 'Head_end' AND from_frame = 18",
      "SELECT trajectory" + at + " AND joint = 0 AND to_frame = 10",
  };
}

// The answer to `sql`: its first column's text or bytes, or "error: <message>".
std::string answer(sqlite3* db, const std::string& sql) {
  std::string error;
  std::vector<std::vector<std::string>> rows = motion_test::select(db, sql, {}, &error);
  if (!error.empty()) return "error: " + error;
  if (rows.size() != 1 || rows[0].empty()) return "error: " + std::to_string(rows.size()) + " rows";
  return rows[0][0];
}

// The undamaged library's answers to every read of every clip.
const std::map<std::string, std::string>& intact_answers() {
  static const std::map<std::string, std::string> answers = [] {
    std::map<std::string, std::string> out;
    Db db(library_file());
    for (const std::string& name : clip_names()) {
      for (const std::string& q : reads(name)) {
        out[q] = answer(db.get(), q);
        EXPECT_EQ(out[q].rfind("error: ", 0), std::string::npos) << q << ": " << out[q];
      }
    }
    return out;
  }();
  return answers;
}

// Every read of the clips `changed` in `db` (and `motion`, which reads every
// row, of the others) gives the intact answer or an error naming its clip; the
// reads in `must_fail` fail. Returns how many reads failed.
int check_reads(sqlite3* db, const std::vector<std::string>& changed, const std::vector<std::string>& must_fail,
                const std::string& what) {
  int failed = 0;
  for (const std::string& name : clip_names()) {
    const bool all = std::find(changed.begin(), changed.end(), name) != changed.end();
    std::vector<std::string> qs = reads(name);
    if (!all) qs.resize(1);  // reads() starts with motion
    for (const std::string& q : qs) {
      const std::string got = answer(db, q);
      const bool error = got.rfind("error: ", 0) == 0;
      failed += error ? 1 : 0;
      if (error) {
        EXPECT_NE(got.find("clip '" + name + "'"), std::string::npos) << what << ": " << q << ": " << got;
      } else {
        EXPECT_TRUE(got == intact_answers().at(q)) << what << ": " << q << " gave another answer, and no error";
      }
      if (std::find(must_fail.begin(), must_fail.end(), q) != must_fail.end()) {
        EXPECT_TRUE(error) << what << ": " << q << " must fail";
      }
    }
  }
  return failed;
}

std::vector<std::int64_t> chunk_keys(Db& db, const std::string& where = "") {
  std::vector<std::int64_t> keys;
  for (const std::string& k : db.rows("SELECT id FROM lib_chunk " + where + " ORDER BY id"))
    keys.push_back(std::stoll(k));
  return keys;
}

std::int64_t clip_of_key(std::int64_t key) { return (key >> 26) & 0xFFFFFFFF; }

// A clip id no clip of the test library has.
constexpr std::int64_t kSpareClip = 4000000000;

// Issue 19, finding 4: a damaged chunk row (same size, other bytes) fails
// every read that returns its bytes, `motion` and a whole `clip` included.
TEST(LibraryIntegrity, DamagedRowsFailEveryReadThatReturnsThem) {
  (void)intact_answers();
  Db keys_db(library_file());
  const std::vector<std::int64_t> keys = chunk_keys(keys_db);
  ASSERT_EQ(keys.size(), 50u);  // headers and chunks: 4 + 7 (3 heads) + 10 + 16, 7, 2 x 3
  for (std::int64_t key : keys) {
    const std::string name = keys_db.one("SELECT name FROM lib WHERE rowid = " + std::to_string(clip_of_key(key)));
    Db db(copy_of_library("damaged"));
    Bytes data =
        motion_test::bytes_of(motion_test::one(db.get(), "SELECT data FROM lib_chunk WHERE id = ?1", {key}, name));
    ASSERT_FALSE(data.empty());
    data[data.size() / 2] ^= 0x5A;
    std::string error;
    motion_test::select(db.get(), "UPDATE lib_chunk SET data = ?2 WHERE id = ?1", {key, data}, &error);
    ASSERT_EQ(error, "");
    const std::string at = " FROM lib WHERE name = '" + name + "'";
    const std::string what = "clip '" + name + "', row " + std::to_string(key) + " damaged";
    check_reads(db.get(), {name}, {"SELECT motion" + at, "SELECT clip" + at}, what);
    // The error names the clip and the stream offset.
    error = answer(db.get(), "SELECT clip" + at);
    EXPECT_NE(error.find("motion: clip '" + name + "': stream offset "), std::string::npos) << what << ": " << error;
  }
}

// An INSERT checks every chunk's CRC, also of chunks no decode reads: here an
// SPBLF stream whose header claims a level above 0, and whose level-1 chunks are damaged.
TEST(LibraryIntegrity, InsertChecksEveryChunk) {
  motion::EncodeOptions o;
  o.codec = motion::CodecId::kSpblf;
  o.mode = motion::CodingMode::kLossless;
  o.segment = 16;
  motion::StatusOr<Bytes> good =
      motion::encode_clip(motion::synth_clip(motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 40), o);
  ASSERT_TRUE(good.ok());
  motion::StatusOr<motion::stream::StreamHeader> h = motion::stream::parse_stream_header(good->data(), good->size());
  ASSERT_TRUE(h.ok());
  std::vector<Bytes> chunks;
  for (const motion::stream::ChunkEntry& c : h->chunks) {
    chunks.emplace_back(good->begin() + static_cast<std::ptrdiff_t>(c.offset),
                        good->begin() + static_cast<std::ptrdiff_t>(c.offset + c.size));
  }
  const std::size_t level0 = h->chunks.size();
  for (std::size_t i = 0; i < level0; ++i) {
    motion::stream::ChunkEntry c = h->chunks[i];
    c.level = 1;
    h->chunks.push_back(c);
    chunks.push_back(chunks[i]);
  }
  h->levels = 1;
  Bytes crafted = motion::stream::write_stream(*h, chunks);
  Db db(":memory:");
  ASSERT_EQ(db.exec("CREATE VIRTUAL TABLE lib USING motion_library(name TEXT)"), "");
  std::string error;
  db.rows("INSERT INTO lib(name, motion) VALUES('crafted', ?1)", {}, &crafted, &error);
  ASSERT_EQ(error, "") << "the crafted stream is valid before the damage";
  crafted[h->chunks.back().offset + 2] ^= 0x40;  // a level-1 chunk: decode_stream never reads it
  ASSERT_TRUE(motion::decode_stream(crafted.data(), crafted.size()).ok());
  db.rows("INSERT INTO lib(name, motion) VALUES('damaged', ?1)", {}, &crafted, &error);
  EXPECT_NE(error.find("clip 'damaged': stream offset " + std::to_string(h->chunks.back().offset) + ": chunk " +
                       std::to_string(h->chunks.size() - 1)),
            std::string::npos)
      << error;
  EXPECT_EQ(db.one("SELECT count(*) FROM lib"), "1");
}

// Moves the rows of clip `from` that `slots` selects (an SQL condition on the key `id`) to clip `to`.
void move_rows(Db& db, std::int64_t from, std::int64_t to, const std::string& slots) {
  std::string error;
  motion_test::select(
      db.get(),
      "UPDATE lib_chunk SET id = id + ((?2 - ?1) << 26) WHERE ((id >> 26) & 4294967295) = ?1 AND (" + slots + ")",
      {from, to}, &error);
  EXPECT_EQ(error, "");
}

std::int64_t clip_id(Db& db, const std::string& name) {
  return std::stoll(db.one("SELECT rowid FROM lib WHERE name = ?1", {name}));
}

// Swaps rows between each pair of clips in every way (all of them, the header
// rows, the chunk heads, the other chunk rows), each on a fresh copy of the
// library, and checks every read; `without_digest`: on a copy whose clip table
// has lost its digest column, as a table made before it.
void check_swaps(const std::vector<std::pair<const char*, const char*>>& pairs, bool without_digest) {
  (void)intact_answers();
  const struct {
    const char* what;
    const char* slots;
    bool every_read_fails;  // every read of both clips reads what was swapped
  } kSwaps[] = {{"all rows", "1", true},
                {"header rows", "(id >> 58) = 0", true},
                {"chunk heads", "(id >> 58) = 1", false},
                {"chunk rows", "(id >> 58) >= 2", false}};
  for (const auto& [a, b] : pairs) {
    for (const auto& swap : kSwaps) {
      const std::string path = copy_of_library("swapped");
      if (without_digest) {
        Db old(path);
        ASSERT_EQ(old.exec("ALTER TABLE lib_clip DROP COLUMN digest"), "");
      }
      Db db(path);
      const std::int64_t ia = clip_id(db, a);
      const std::int64_t ib = clip_id(db, b);
      const std::string moved =
          db.one(std::string("SELECT count(*) FROM lib_chunk WHERE ((id >> 26) & 4294967295) IN (") +
                 std::to_string(ia) + ", " + std::to_string(ib) + ") AND (" + swap.slots + ")");
      move_rows(db, ia, kSpareClip, swap.slots);
      move_rows(db, ib, ia, swap.slots);
      move_rows(db, kSpareClip, ib, swap.slots);
      std::vector<std::string> must_fail;
      if (swap.every_read_fails) {
        for (const std::string& q : reads(a)) must_fail.push_back(q);
        for (const std::string& q : reads(b)) must_fail.push_back(q);
      }
      const std::string what =
          std::string(a) + " and " + b + ": " + swap.what + " swapped" + (without_digest ? " (no digest column)" : "");
      const int failed = check_reads(db.get(), {a, b}, must_fail, what);
      if (moved != "0") {
        EXPECT_GT(failed, 0) << what;
      }
    }
  }
}

// Issue 19, finding 3: rows swapped between two clips never make a clip give
// the other's data: each read fails naming its clip, or gives its own intact
// answer. The twins have the same facts: only the digest tells their rows apart.
TEST(LibraryBinding, RowsSwappedBetweenClipsNeverGiveTheOtherClipsData) {
  check_swaps({{"spblf", "ikbp"}, {"ikbp", "ikbp2"}, {"fkbc", "dwt"}, {"twin_a", "twin_b"}, {"spblf", "twin_a"}},
              false);
}

// A table without the digest column (made before it) checks the facts and
// the CRCs: every swap but one of whole clips with the same facts (the twins,
// docs/library.md) fails; chunk heads are read with their chunks, whose CRCs bind them.
TEST(LibraryBinding, TablesWithoutTheDigestCatchEverySwapButOfTwins) {
  check_swaps({{"spblf", "ikbp"}, {"ikbp", "ikbp2"}, {"fkbc", "dwt"}, {"spblf", "twin_a"}}, true);
}

// Clip rows swapped (each clip row given the other's id, so the other's
// stream rows): the same as all rows swapped, the twins included.
TEST(LibraryBinding, ClipRowsSwappedFail) {
  for (const auto& [a, b] : {std::pair("twin_a", "twin_b"), std::pair("spblf", "fkbc")}) {
    Db db(copy_of_library("clip-rows"));
    const std::int64_t ia = clip_id(db, a);
    const std::int64_t ib = clip_id(db, b);
    for (const auto& [from, to] : {std::pair(ia, kSpareClip), std::pair(ib, ia), std::pair(kSpareClip, ib)}) {
      ASSERT_EQ(db.exec("UPDATE lib_clip SET id = " + std::to_string(to) + " WHERE id = " + std::to_string(from)), "");
    }
    std::vector<std::string> must_fail = reads(a);
    for (const std::string& q : reads(b)) must_fail.push_back(q);
    check_reads(db.get(), {a, b}, must_fail, std::string(a) + " and " + b + ": clip rows swapped");
  }
}

// A fact of a clip row edited by hand: every stream read of that clip fails
// (the `frames` column itself shows the edit: it reads the clip row alone).
TEST(LibraryBinding, EditedFactsFailEveryStreamRead) {
  (void)intact_answers();
  const char* const kEdits[] = {
      "frames = frames + 1",
      "frames = frames + 0.5",
      "frames = 'forty'",
      "frame_time = frame_time * 2",
      "frame_time = CAST(frame_time AS TEXT)",
      "codec = CASE codec WHEN 'ibkf' THEN 'spblf' ELSE 'ibkf' END",
      "mode = CASE mode WHEN 'step' THEN 'lossless' ELSE 'step' END",
      "levels = levels + 1",
      "bytes = bytes - 1",
  };
  for (const char* name : {"spblf", "ikbp", "fkbc"}) {
    for (const char* edit : kEdits) {
      Db db(copy_of_library("facts"));
      ASSERT_EQ(db.exec(std::string("UPDATE lib_clip SET ") + edit + " WHERE name = '" + name + "'"), "");
      check_reads(db.get(), {name}, reads(name), std::string(name) + ": " + edit);
    }
  }
}

// The digest itself edited: every stream read of the clip fails; NULL is refused.
TEST(LibraryBinding, EditedDigestFailsEveryStreamRead) {
  (void)intact_answers();
  for (const char* name : {"spblf", "ikbp"}) {
    for (const char* edit : {"digest = zeroblob(length(digest))", "digest = substr(digest, 1, 8)",
                             "digest = digest || x'00'", "digest = CAST(digest AS TEXT)"}) {
      Db db(copy_of_library("digest"));
      ASSERT_EQ(db.exec(std::string("UPDATE lib_clip SET ") + edit + " WHERE name = '" + name + "'"), "");
      const std::string what = std::string(name) + ": " + edit;
      if (std::string(name) == "spblf" && std::string(edit).find("substr") != std::string::npos) {
        check_reads(db.get(), {name}, {}, what);  // the same 8 bytes: nothing changed
      } else {
        check_reads(db.get(), {name}, reads(name), what);
      }
    }
  }
  Db db(copy_of_library("digest-null"));
  EXPECT_NE(db.exec("UPDATE lib_clip SET digest = NULL").find("NOT NULL constraint failed"), std::string::npos);
}

}  // namespace
