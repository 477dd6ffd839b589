// The motion_library virtual table (extension/library_*.cc) through SQLite:
// writes, transactions, failures that must lose nothing, and which shadow rows
// a level / range / trajectory read fetches (rows removed on purpose + counting VFS).
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "library_counting_vfs.h"
#include "library_test_db.h"
#include "motion/bvh.h"
#include "motion/codec.h"
#include "motion/synth.h"
#include "shared/library_hash.h"

namespace {

namespace fs = std::filesystem;
using motion_test::builtin_bvh;
using motion_test::Db;
using motion_test::temp_db;

// Every stored row count: clips and shadow rows.
std::string counts(Db& db) {
  return db.one(
      "SELECT (SELECT count(*) FROM lib) || '/' || (SELECT count(*) FROM lib_clip) || '/' || "
      "(SELECT count(*) FROM lib_chunk)");
}

// A library of the four builtin clips, lossless, 16-frame segments (many chunks per clip).
void fill(Db& db) {
  ASSERT_EQ(db.exec("CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, style TEXT, "
                    "options='{\"codec\":\"ikbp\",\"lossless\":true,\"segment\":16}')"),
            "");
  for (const motion::SynthClip& c : motion::builtin_clips()) {
    db.rows("INSERT INTO lib(name, style, motion) VALUES(?1, 'synth', ?2)", {c.name, motion::format_bvh(c.clip)});
  }
}

TEST(LibraryTable, InsertsBvhAndGivesItBackExactly) {
  const std::string path = temp_db("roundtrip");
  Db db(path);
  fill(db);
  EXPECT_EQ(db.one("SELECT group_concat(name || ':' || frames, ',') FROM lib"),
            "walk_cmu:480,walk_bandai:120,dance_bandai:300,kick_bandai:66");
  const std::string walk = builtin_bvh("walk_cmu");
  EXPECT_EQ(db.one("SELECT bvh FROM lib WHERE name = 'walk_cmu'"), walk);
  // The hash is FNV-1a of the inserted bytes, the one `motion import` computes for files.
  EXPECT_EQ(db.one("SELECT hash FROM lib WHERE name = 'walk_cmu'"),
            std::to_string(motion::library::content_hash_sql(walk.data(), walk.size())));
  // 480 frames in 16-frame chunks: 30 chunk rows and a header row.
  EXPECT_EQ(db.one("SELECT count(*) FROM lib_chunk WHERE (id >> 26) & 4294967295 = "
                   "(SELECT rowid FROM lib WHERE name = 'walk_cmu')"),
            "31");
  // A stream BLOB inserts as is; motion gives it back byte for byte.
  std::vector<std::string> stream = db.rows("SELECT hex(motion) FROM lib WHERE name = 'dance_bandai'");
  ASSERT_EQ(stream.size(), 1u);
  ASSERT_EQ(db.exec("INSERT INTO lib(name, motion) SELECT 'copy', motion FROM lib WHERE name = 'dance_bandai'"), "");
  EXPECT_EQ(db.one("SELECT hex(motion) FROM lib WHERE name = 'copy'"), stream[0]);
  EXPECT_EQ(db.one("PRAGMA integrity_check"), "ok");
}

TEST(LibraryTable, UpdateDeleteAndRollback) {
  const std::string path = temp_db("update");
  Db db(path);
  fill(db);
  const std::string before = counts(db);
  EXPECT_EQ(before, "4/4/" + std::to_string(4 + 30 + 19 + 5 + 8));
  ASSERT_EQ(db.exec("UPDATE lib SET style = 'changed' WHERE name = 'kick_bandai'"), "");
  EXPECT_EQ(db.one("SELECT style || ':' || frames FROM lib WHERE name = 'kick_bandai'"), "changed:66");
  EXPECT_EQ(counts(db), before);
  // A new stream replaces the chunks (66 frames -> 120 frames) and the facts.
  db.rows("UPDATE lib SET motion = ?1 WHERE name = 'kick_bandai'", {builtin_bvh("walk_bandai")});
  EXPECT_EQ(db.one("SELECT frames FROM lib WHERE name = 'kick_bandai'"), "120");
  EXPECT_EQ(db.one("SELECT bvh FROM lib WHERE name = 'kick_bandai'"), builtin_bvh("walk_bandai"));
  const std::string after_update = counts(db);
  EXPECT_EQ(after_update, "4/4/" + std::to_string(4 + 30 + 19 + 8 + 8));
  // A rowid change moves the chunks.
  ASSERT_EQ(db.exec("UPDATE lib SET rowid = 77 WHERE name = 'kick_bandai'"), "");
  EXPECT_EQ(db.one("SELECT length(bvh) > 0 FROM lib WHERE rowid = 77"), "1");
  EXPECT_EQ(counts(db), after_update);
  // Delete, then roll back: everything is back.
  ASSERT_EQ(db.exec("BEGIN; DELETE FROM lib WHERE name LIKE 'walk%'; UPDATE lib SET style = 'x';"), "");
  EXPECT_EQ(counts(db), "2/2/" + std::to_string(2 + 19 + 8));
  ASSERT_EQ(db.exec("ROLLBACK"), "");
  EXPECT_EQ(counts(db), after_update);
  EXPECT_EQ(db.one("SELECT bvh FROM lib WHERE name = 'walk_cmu'"), builtin_bvh("walk_cmu"));
  EXPECT_EQ(db.one("SELECT group_concat(style) FROM lib"), "synth,synth,synth,changed");
  ASSERT_EQ(db.exec("DELETE FROM lib WHERE name = 'walk_cmu'"), "");
  EXPECT_EQ(counts(db), "3/3/" + std::to_string(3 + 19 + 8 + 8));
  EXPECT_EQ(db.one("PRAGMA integrity_check"), "ok");
  // Read-only columns refuse assignments that change them.
  EXPECT_NE(db.exec("UPDATE lib SET frames = 5").find("read-only"), std::string::npos);
  EXPECT_EQ(db.exec("UPDATE lib SET frames = frames"), "");
}

TEST(LibraryTable, FailedInsertsLoseNothing) {
  const std::string path = temp_db("failed");
  Db db(path);
  fill(db);
  const std::string before = counts(db);
  const std::string bad =
      "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n}\nMOTION\nFrames: 3\nFrame Time: 0.1\n1\n2\n";
  std::string error;
  db.rows("INSERT INTO lib(name, motion) VALUES('bad', ?1)", {bad}, nullptr, &error);
  EXPECT_NE(error.find("clip 'bad':12:1"), std::string::npos) << error;
  EXPECT_EQ(counts(db), before);
  // Inside a transaction: the failed statement goes, the earlier insert stays until ROLLBACK.
  ASSERT_EQ(db.exec("BEGIN"), "");
  db.rows("INSERT INTO lib(name, motion) VALUES('new', ?1)", {builtin_bvh("kick_bandai")});
  error.clear();
  db.rows("INSERT INTO lib(name, motion) VALUES('walk_cmu', ?1)", {builtin_bvh("kick_bandai")}, nullptr, &error);
  EXPECT_NE(error.find("a clip named 'walk_cmu' is already in lib"), std::string::npos) << error;
  EXPECT_EQ(db.one("SELECT count(*) FROM lib"), "5");
  ASSERT_EQ(db.exec("COMMIT"), "");
  EXPECT_EQ(counts(db), "5/5/" + std::to_string(std::stoi(before.substr(4)) + 1 + 5));
  // Corrupt and truncated stream BLOBs are refused: a full decode checks every chunk.
  const std::vector<std::uint8_t> stream = db.blob("SELECT motion FROM lib WHERE name = 'walk_bandai'");
  ASSERT_FALSE(stream.empty());
  std::vector<std::uint8_t> corrupt = stream;
  corrupt[corrupt.size() - 10] ^= 0x40;
  error.clear();
  db.rows("INSERT INTO lib(name, motion) VALUES(?1, ?2)", {"corrupt"}, &corrupt, &error);
  EXPECT_NE(error.find("checksum"), std::string::npos) << error;
  std::vector<std::uint8_t> cut(stream.begin(), stream.begin() + static_cast<std::ptrdiff_t>(stream.size() / 2));
  error.clear();
  db.rows("INSERT INTO lib(name, motion) VALUES(?1, ?2)", {"cut"}, &cut, &error);
  EXPECT_NE(error.find("declares"), std::string::npos) << error;
  EXPECT_NE(db.exec("INSERT INTO lib(name, motion) VALUES('n', 42)").find("BVH text or a motion stream BLOB"),
            std::string::npos);
  EXPECT_NE(db.exec("INSERT INTO lib(motion) VALUES('x')").find("needs a name"), std::string::npos);
  EXPECT_NE(db.exec("INSERT INTO lib(name, motion, frames) VALUES('x', 'y', 3)").find("computed from the stream"),
            std::string::npos);
  EXPECT_EQ(counts(db), "5/5/" + std::to_string(std::stoi(before.substr(4)) + 1 + 5));
  EXPECT_EQ(db.one("PRAGMA integrity_check"), "ok");
}

TEST(LibraryTable, BadArgumentsAndParameters) {
  Db db(temp_db("args"));
  EXPECT_NE(db.exec("CREATE VIRTUAL TABLE a USING motion_library(name TEXT, frames INT)").find("is taken"),
            std::string::npos);
  EXPECT_NE(db.exec("CREATE VIRTUAL TABLE a USING motion_library(x INT NOT NULL)").find("name and a type only"),
            std::string::npos);
  EXPECT_NE(db.exec("CREATE VIRTUAL TABLE a USING motion_library(codec=ikbp)").find("unknown option"),
            std::string::npos);
  EXPECT_NE(db.exec("CREATE VIRTUAL TABLE a USING motion_library(options='{\"codec\":1}')").find("options"),
            std::string::npos);
  EXPECT_EQ(db.one("SELECT count(*) FROM sqlite_schema"), "0");
  fill(db);
  EXPECT_NE(db.exec("SELECT bvh FROM lib WHERE level = -1").find("level must be 0 or more"), std::string::npos);
  EXPECT_NE(db.exec("SELECT bvh FROM lib WHERE name = 'walk_cmu' AND from_frame = 5 AND to_frame = 480")
                .find("outside the clip's frames 0..479"),
            std::string::npos);
  EXPECT_NE(
      db.exec("SELECT trajectory FROM lib WHERE name = 'walk_cmu' AND joint = 'Nope'").find("no joint named 'Nope'"),
      std::string::npos);
  EXPECT_EQ(db.one("SELECT count(*) FROM lib WHERE level = NULL"), "0");
  // A parameter from another table (a join) is honoured.
  EXPECT_EQ(db.one("SELECT group_concat(length(l.bvh) > 0) FROM (SELECT 2 AS lv) p JOIN lib l ON l.level = p.lv "
                   "WHERE l.name = 'walk_cmu'"),
            "1");
}

TEST(LibraryTable, RenameDropAndShadowProtection) {
  Db db(temp_db("rename"));
  fill(db);
  ASSERT_EQ(db.exec("ALTER TABLE lib RENAME TO lib2"), "");
  EXPECT_EQ(
      db.one("SELECT group_concat(name) FROM (SELECT name FROM sqlite_schema WHERE type = 'table' ORDER BY name)"),
      "lib2,lib2_bbox,lib2_bbox_node,lib2_bbox_parent,lib2_bbox_rowid,lib2_boxclip,lib2_chunk,lib2_clip,lib2_model,"
      "lib2_pose,"
      "lib2_skeleton");
  EXPECT_EQ(db.one("SELECT frames FROM lib2 WHERE name = 'kick_bandai'"), "66");
  // With SQLITE_DBCONFIG_DEFENSIVE, ordinary SQL cannot write the shadow tables.
  sqlite3_db_config(db.get(), SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  EXPECT_NE(db.exec("DELETE FROM lib2_chunk"), "");
  EXPECT_NE(db.exec("DELETE FROM lib2_pose"), "");
  EXPECT_NE(db.exec("DELETE FROM lib2_model"), "");
  EXPECT_EQ(db.exec("DELETE FROM lib2 WHERE name = 'kick_bandai'"), "");
  ASSERT_EQ(db.exec("DROP TABLE lib2"), "");
  EXPECT_EQ(db.one("SELECT count(*) FROM sqlite_schema"), "0");
}

// Leaves only `keep` of the clip's rows in <table>_chunk (a fresh copy of
// the library at `path` each time): a read that fetches any other row of the
// clip fails with "its row is missing", and one that skips a kept row cannot
// tell, so each case also deletes one kept row and expects the read to fail.
std::string copy_keeping(const std::string& path, std::int64_t clip, const std::vector<std::int64_t>& keep,
                         const std::string& name) {
  const std::string copy = temp_db(name);
  fs::copy_file(path, copy, fs::copy_options::overwrite_existing);
  Db db(copy);
  std::string list;
  for (std::int64_t k : keep) list += (list.empty() ? "" : ",") + std::to_string(k);
  EXPECT_EQ(db.exec("DELETE FROM lib_chunk WHERE (id >> 26) & 4294967295 = " + std::to_string(clip) +
                    " AND id NOT IN (" + list + ")"),
            "");
  return copy;
}

std::vector<std::int64_t> expected_keys(const motion::StreamInfo& info, std::int64_t clip, int level, int from,
                                        int to) {
  std::vector<std::int64_t> keys = {clip << 26};
  for (int i : motion::needed_chunks(info, level, from, to)) {
    keys.push_back((std::int64_t{31 - info.chunks[static_cast<std::size_t>(i)].level} << 58) | (clip << 26) | i);
  }
  return keys;
}

motion::StreamInfo stream_info(Db& db, const std::string& name) {
  const std::vector<std::uint8_t> bytes = db.blob("SELECT motion FROM lib WHERE name = ?1", {name});
  motion::StatusOr<motion::StreamInfo> info = motion::read_stream_info(bytes.data(), bytes.size());
  EXPECT_TRUE(info.ok()) << info.status().message();
  return info.ok() ? *info : motion::StreamInfo();
}

TEST(LibraryTable, ReadsOnlyTheNeededChunkRows) {
  const std::string path = temp_db("needed");
  {
    Db db(path);
    fill(db);
  }
  Db db(path);
  const motion::StreamInfo info = stream_info(db, "walk_cmu");
  ASSERT_EQ(info.chunks.size(), 30u);
  const std::int64_t clip = std::stoll(db.one("SELECT rowid FROM lib WHERE name = 'walk_cmu'"));
  const struct {
    const char* sql;
    int level, from, to;
  } kCases[] = {
      {"SELECT length(bvh) FROM lib WHERE name = 'walk_cmu' AND from_frame = 100 AND to_frame = 119", 0, 100, 119},
      {"SELECT length(clip) FROM lib WHERE name = 'walk_cmu' AND from_frame = 100 AND to_frame = 199", 0, 100, 199},
      {"SELECT length(trajectory) FROM lib WHERE name = 'walk_cmu' AND joint = 'LeftToeBase' AND from_frame = 470", 0,
       470, 479},
      {"SELECT length(bvh) FROM lib WHERE name = 'walk_cmu' AND level = 2 AND from_frame = 32 AND to_frame = 40", 2, 32,
       40},
      {"SELECT length(motion) FROM lib WHERE name = 'walk_cmu'", 0, 0, 479},
  };
  for (const auto& c : kCases) {
    std::vector<std::int64_t> keep = expected_keys(info, clip, c.level, c.from, c.to);
    {
      Db only(copy_keeping(path, clip, keep, "needed-only"));
      EXPECT_EQ(only.exec(c.sql), "") << c.sql;
    }
    keep.pop_back();
    Db fewer(copy_keeping(path, clip, keep, "needed-fewer"));
    EXPECT_NE(fewer.exec(c.sql).find("its row is missing"), std::string::npos) << c.sql;
  }
  // A long clip in 240-frame segments: frames 100..199 read one chunk of 20,
  // and the bytes read from the file (cold cache) show it.
  {
    Db w(path);
    ASSERT_EQ(w.exec("CREATE VIRTUAL TABLE big USING motion_library(name TEXT, "
                     "options='{\"lossless\":true,\"segment\":240}')"),
              "");
    w.rows("INSERT INTO big(name, motion) VALUES('long', ?1)",
           {motion::format_bvh(motion::synth_clip(motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 4800))});
  }
  ASSERT_EQ(motion::cli::register_counting_vfs(), SQLITE_OK);
  auto bytes_read = [&](const std::string& sql) {
    Db fresh(path, motion::cli::kCountingVfs);
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(fresh.get(), sql.c_str(), -1, &s, nullptr), SQLITE_OK);
    motion::cli::reset_read_counts();
    while (sqlite3_step(s) == SQLITE_ROW) {
    }
    sqlite3_finalize(s);
    return motion::cli::read_bytes();
  };
  const std::uint64_t part =
      bytes_read("SELECT length(bvh) FROM big WHERE name = 'long' AND from_frame = 100 AND to_frame = 199");
  const std::uint64_t whole = bytes_read("SELECT length(bvh) FROM big WHERE name = 'long'");
  const std::vector<std::uint8_t> bytes = db.blob("SELECT motion FROM big");
  motion::StatusOr<motion::StreamInfo> big = motion::read_stream_info(bytes.data(), bytes.size());
  ASSERT_TRUE(big.ok());
  ASSERT_EQ(big->chunks.size(), 20u);
  std::size_t needed = big->header_bytes;
  for (int i : motion::needed_chunks(*big, 0, 100, 199)) needed += big->chunks[static_cast<std::size_t>(i)].size;
  EXPECT_LT(part, whole / 5) << part << " of " << whole;
  // The needed rows' pages and the b-tree pages on the way (roots and leaves of the name index, the clip and chunk
  // tables).
  EXPECT_LE(part, needed + 8 * 4096u) << part << ", needed " << needed;
}

// The table-valued functions decode only the frames their WHERE on `frame`
// leaves: with the last chunk damaged, a query on the first frames still works.
TEST(TableFunctions, WhereOnFrameDecodesOnlyTheCoveringSegments) {
  motion::EncodeOptions o;
  o.codec = motion::CodecId::kSpblf;
  o.mode = motion::CodingMode::kLossless;
  o.segment = 32;
  motion::StatusOr<std::vector<std::uint8_t>> bytes =
      motion::encode_clip(motion::synth_clip(motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 128), o);
  ASSERT_TRUE(bytes.ok());
  std::vector<std::uint8_t> damaged = *bytes;
  damaged[damaged.size() - 3] ^= 0x40;  // inside the last chunk (frames 96..127)
  Db db(":memory:");
  for (const char* fn : {"motion_channels(?1)", "motion_positions(?1)", "motion_trajectory(?1, 'Head')"}) {
    const std::string from = std::string(" FROM ") + fn;
    std::string error;
    EXPECT_EQ(db.rows("SELECT count(DISTINCT frame)" + from + " WHERE frame BETWEEN 10 AND 40", {}, &damaged, &error),
              std::vector<std::string>{"31"})
        << fn << ": " << error;
    db.rows("SELECT count(*)" + from, {}, &damaged, &error);
    EXPECT_NE(error.find("checksum"), std::string::npos) << fn << ": " << error;
    error.clear();
    db.rows("SELECT count(*)" + from + " WHERE frame >= 90", {}, &damaged, &error);
    EXPECT_NE(error.find("checksum"), std::string::npos) << fn << ": " << error;
  }
}

// A header row whose stream is longer than SQLITE_LIMIT_LENGTH is refused
// (SQLITE_TOOBIG) before the read buffer is sized from it.
TEST(LibraryTable, StreamsAboveTheLengthLimitAreRefusedBeforeReading) {
  Db db(":memory:");
  fill(db);
  const int bytes = std::stoi(db.one("SELECT bytes FROM lib WHERE name = 'walk_cmu'"));
  sqlite3_limit(db.get(), SQLITE_LIMIT_LENGTH, bytes - 1);
  sqlite3_stmt* s = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(
                db.get(), "SELECT length(bvh) FROM lib WHERE name = 'walk_cmu' AND from_frame = 0 AND to_frame = 1", -1,
                &s, nullptr),
            SQLITE_OK);
  EXPECT_EQ(sqlite3_step(s), SQLITE_TOOBIG);
  EXPECT_NE(std::string(sqlite3_errmsg(db.get())).find("more than SQLITE_LIMIT_LENGTH"), std::string::npos)
      << sqlite3_errmsg(db.get());
  sqlite3_finalize(s);
  sqlite3_limit(db.get(), SQLITE_LIMIT_LENGTH, bytes);
  EXPECT_EQ(db.exec("SELECT length(bvh) FROM lib WHERE name = 'walk_cmu' AND from_frame = 0 AND to_frame = 1"), "");
}

// A lossy IKBP stream: a trajectory of a tip reads the header and the covering
// chunks' heads (the tip streams, rows of slot 1) only, and every other read
// needs heads and bodies both.
TEST(LibraryTable, TipTrajectoriesReadOnlyTheChunkHeads) {
  const std::string path = temp_db("heads");
  {
    Db db(path);
    ASSERT_EQ(db.exec("CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, "
                      "options='{\"codec\":\"ikbp\",\"max_error\":0.1,\"segment\":32}')"),
              "");
    db.rows("INSERT INTO lib(name, motion) VALUES('walk', ?1)", {builtin_bvh("walk_cmu")});
  }
  Db db(path);
  const motion::StreamInfo info = stream_info(db, "walk");
  ASSERT_EQ(info.chunks.size(), 15u);
  const std::vector<std::uint8_t> bytes = db.blob("SELECT motion FROM lib WHERE name = 'walk'");
  const int tip = info.skeleton.find("LeftToeBase_end");
  ASSERT_GE(tip, 0);
  motion::StatusOr<motion::TrajectoryReads> reads = motion::trajectory_reads(bytes.data(), bytes.size(), tip, 40, 130);
  ASSERT_TRUE(reads.ok()) << reads.status().message();
  ASSERT_TRUE(reads->heads_only);
  ASSERT_EQ(reads->chunks, (std::vector<int>{1, 2, 3, 4}));
  const std::string sql =
      "SELECT trajectory FROM lib WHERE name = 'walk' AND joint = 'LeftToeBase_end' AND "
      "from_frame = 40 AND to_frame = 130";
  const std::string expected = db.one(sql);
  std::vector<std::int64_t> keep = {std::int64_t{1} << 26};
  for (int i : reads->chunks) keep.push_back((std::int64_t{1} << 58) | (std::int64_t{1} << 26) | i);
  {
    Db only(copy_keeping(path, 1, keep, "heads-only"));
    EXPECT_EQ(only.one(sql), expected);
    // The end effector itself is not a tip: forward kinematics of whole chunks.
    EXPECT_NE(only.exec("SELECT trajectory FROM lib WHERE joint = 'LeftToeBase' AND from_frame = 40 AND to_frame = 130")
                  .find("missing"),
              std::string::npos);
  }
  keep.pop_back();
  {
    Db fewer(copy_keeping(path, 1, keep, "heads-fewer"));
    EXPECT_NE(fewer.exec(sql).find("its row is missing"), std::string::npos);
  }
  // Whole reads need the heads: without chunk 0's head the stream is incomplete.
  std::vector<std::int64_t> no_head = expected_keys(info, 1, 0, 0, info.frames - 1);
  for (std::size_t i = 1; i < info.chunks.size(); ++i)
    no_head.push_back((std::int64_t{1} << 58) | (std::int64_t{1} << 26) | i);
  Db headless(copy_keeping(path, 1, no_head, "heads-headless"));
  EXPECT_NE(headless.exec("SELECT length(motion) FROM lib").find("index says"), std::string::npos);
  // The trajectory equals the codec's on the whole stream.
  motion::StatusOr<std::vector<Eigen::Vector3d>> points =
      motion::decode_trajectory(bytes.data(), bytes.size(), tip, 40, 130);
  ASSERT_TRUE(points.ok());
  ASSERT_EQ(points->size(), 91u);
  for (int k : {0, 90}) {
    const std::string at = "$[" + std::to_string(k) + "]";
    const std::string point =
        db.one("SELECT json_extract(trajectory, '" + at + "[0]') || ' ' || json_extract(trajectory, '" + at +
               "[2]') FROM lib WHERE joint = 'LeftToeBase_end' AND from_frame = 40 AND to_frame = 130");
    const std::size_t space = point.find(' ');
    ASSERT_NE(space, std::string::npos) << point;
    EXPECT_NEAR(std::stod(point.substr(0, space)), (*points)[static_cast<std::size_t>(k)].x(), 1e-9);
    EXPECT_NEAR(std::stod(point.substr(space + 1)), (*points)[static_cast<std::size_t>(k)].z(), 1e-9);
  }
}

// A progressive stream: a level-L read fetches the header and the chunks of levels >= L only.
TEST(LibraryTable, LevelReadsSkipTheFinerLevels) {
  Db db(":memory:");
  // FKBC is the progressive codec of every build: a table or an encode that fails is a failure.
  ASSERT_EQ(
      db.exec("CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, options='{\"codec\":\"fkbc\",\"step\":0.5}')"),
      "");
  std::string error;
  db.rows("INSERT INTO lib(name, motion) VALUES('walk', ?1)", {builtin_bvh("walk_bandai")}, nullptr, &error);
  ASSERT_EQ(error, "") << "fkbc encode of walk_bandai";
  const motion::StreamInfo info = stream_info(db, "walk");
  ASSERT_GT(info.levels, 0);
  const std::string path = temp_db("levels");
  ASSERT_EQ(db.exec("VACUUM INTO '" + path + "'"), "");
  for (int level = 0; level <= info.levels; ++level) {
    const std::string sql = "SELECT length(clip) FROM lib WHERE name = 'walk' AND level = " + std::to_string(level);
    std::vector<std::int64_t> keep = expected_keys(info, 1, level, 0, info.frames - 1);
    if (level > 0) {
      EXPECT_LT(keep.size(), info.chunks.size() + 1) << "level " << level;
    }
    {
      Db only(copy_keeping(path, 1, keep, "level-only"));
      EXPECT_EQ(only.exec(sql), "") << sql;
    }
    keep.pop_back();
    Db fewer(copy_keeping(path, 1, keep, "level-fewer"));
    EXPECT_NE(fewer.exec(sql).find("its row is missing"), std::string::npos) << sql;
  }
}

}  // namespace
