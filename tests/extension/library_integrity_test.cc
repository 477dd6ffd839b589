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
#include <vector>

#include "library_test_db.h"
#include "motion/bvh.h"
#include "motion/codec.h"
#include "motion/synth.h"
#include "stream/stream_header.h"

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
};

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
    for (const motion_test::SynthRecipe& c : kClips) {
      for (const std::string& q : reads(c.name)) {
        out[q] = answer(db.get(), q);
        EXPECT_EQ(out[q].rfind("error: ", 0), std::string::npos) << q << ": " << out[q];
      }
    }
    return out;
  }();
  return answers;
}

// Every read of every clip in `db` gives the intact answer or an error naming
// its clip; the reads in `must_fail` fail. Returns how many reads failed.
int check_reads(sqlite3* db, const std::vector<std::string>& must_fail, const std::string& what) {
  int failed = 0;
  for (const motion_test::SynthRecipe& c : kClips) {
    for (const std::string& q : reads(c.name)) {
      const std::string got = answer(db, q);
      const bool error = got.rfind("error: ", 0) == 0;
      failed += error ? 1 : 0;
      if (error) {
        EXPECT_NE(got.find(std::string("clip '") + c.name + "'"), std::string::npos)
            << what << ": " << q << ": " << got;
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

// Issue 19, finding 4: a damaged chunk row (same size, other bytes) fails
// every read that returns its bytes, `motion` and a whole `clip` included.
TEST(LibraryIntegrity, DamagedRowsFailEveryReadThatReturnsThem) {
  (void)intact_answers();
  Db keys_db(library_file());
  const std::vector<std::int64_t> keys = chunk_keys(keys_db);
  ASSERT_EQ(keys.size(), 37u);  // headers and chunks: 4 + 7 (3 heads) + 10 + 16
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
    check_reads(db.get(), {"SELECT motion" + at, "SELECT clip" + at}, what);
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

}  // namespace
