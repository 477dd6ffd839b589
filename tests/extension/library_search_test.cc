// motion_search and the spatial index of motion_library (docs/sql.md,
// docs/library.md "Spatial summaries"): its rows are exactly those of the
// brute-force query through motion_trajectory, on synthesized libraries (and
// the corpus when /work/shared/corpus exists); writes, rollbacks and the
// commands keep the index in step; bad arguments and damaged index rows give
// clear errors.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "library_test_db.h"

namespace {

namespace fs = std::filesystem;
using motion_test::Db;
using motion_test::temp_db;

using Rows = std::vector<std::vector<std::string>>;

Rows query(Db& db, const std::string& sql, std::string* error = nullptr) {
  std::string e;
  Rows r = motion_test::select(db.get(), sql, {}, &e);
  if (error) {
    *error = e;
  } else {
    EXPECT_EQ(e, "") << sql;
  }
  return r;
}

// The rows of motion_search('lib', joint) WHERE cond, and of the brute-force
// query through motion_trajectory over every clip that has the joint.
std::string searched(const std::string& joint, const std::string& cond, const std::string& table = "lib") {
  return "SELECT name, frame, printf('%.17g %.17g %.17g', x, y, z) FROM motion_search('" + table + "', " + joint + ")" +
         (cond.empty() ? "" : " WHERE " + cond) + " ORDER BY name, frame";
}
std::string brute(const std::string& joint, const std::string& cond, const std::string& table = "lib") {
  const std::string has =
      joint.front() == '\''
          ? "EXISTS (SELECT 1 FROM motion_joints(" + table + ".motion) j WHERE j.name = " + joint + ")"
          : "(SELECT count(*) FROM motion_joints(" + table + ".motion)) > " + joint;
  return "SELECT name, frame, printf('%.17g %.17g %.17g', x, y, z) FROM (SELECT " + table +
         ".name AS name, t.frame AS "
         "frame, t.x AS x, t.y AS y, t.z AS z FROM " +
         table + ", motion_trajectory(" + table + ".motion, " + joint + ") t WHERE " + has + ")" +
         (cond.empty() ? "" : " WHERE " + cond) + " ORDER BY name, frame";
}

void expect_same(Db& db, const std::string& joint, const std::string& cond, const std::string& table = "lib") {
  const Rows s = query(db, searched(joint, cond, table));
  const Rows b = query(db, brute(joint, cond, table));
  EXPECT_EQ(s, b) << joint << " WHERE " << cond;
}

// A library of clips of two skeletons (lossy IKBP by default: tips from
// tip streams), built once per options and copied for each test.
std::string base_library(const std::string& options) {
  static std::map<std::string, std::string> built;
  auto it = built.find(options);
  if (it != built.end()) return it->second;
  const std::string path = temp_db("base" + std::to_string(built.size()));
  {
    Db db(path);
    EXPECT_EQ(db.exec("CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, style TEXT" +
                      (options.empty() ? std::string() : ", options='" + options + "'") + ")"),
              "");
    using motion::SynthAction;
    using motion::SynthStyle;
    const struct {
      const char* name;
      SynthStyle style;
      SynthAction action;
      int frames;
    } clips[] = {{"walk_cmu", SynthStyle::kCmu, SynthAction::kWalk, 50},
                 {"kick_bandai", SynthStyle::kBandai, SynthAction::kKick, 70},
                 {"dance_bandai", SynthStyle::kBandai, SynthAction::kDance, 45},
                 {"walk_bandai", SynthStyle::kBandai, SynthAction::kWalk, 33},
                 // Several blocks of the index (library_boxes.h, kBoxFrames).
                 {"long_cmu", SynthStyle::kCmu, SynthAction::kDance, 300}};
    for (const auto& c : clips) {
      db.rows("INSERT INTO lib(name, style, motion) VALUES(?1, 'synth', ?2)",
              {c.name, motion::format_bvh(motion::synth_clip(c.style, c.action, c.frames))});
    }
  }
  built[options] = path;
  return path;
}

// A fresh copy of the base library.
std::string fill(const std::string& name, const std::string& options = "") {
  const std::string path = temp_db(name);
  fs::copy_file(base_library(options), path, fs::copy_options::overwrite_existing);
  return path;
}

void expect_integrity(Db& db) { EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('integrity-check')"), ""); }

TEST(LibrarySearch, SameRowsAsBruteForce) {
  for (const std::string& options : std::vector<std::string>{std::string(), std::string("{\"lossless\":true}")}) {
    Db db(fill("same", options));
    expect_integrity(db);
    // Hips (node 0 in both skeletons), a joint, an End Site of a tip and node indices.
    const std::string head = db.one(
        "SELECT name FROM motion_joints((SELECT motion FROM lib WHERE name = "
        "'walk_cmu')) WHERE is_end_site LIMIT 1 OFFSET 2");
    for (const std::string& joint :
         std::vector<std::string>{std::string("0"), std::string("5"), "'" + head + "'", std::string("'Hips'")}) {
      const std::string y = db.one("SELECT printf('%.17g', t.y) FROM lib, motion_trajectory(lib.motion, " + joint +
                                   ") t ORDER BY t.y DESC LIMIT 1 OFFSET 12");
      const std::string y_all =
          db.one("SELECT printf('%.17g', avg(t.y)) FROM lib, motion_trajectory(lib.motion, " + joint + ") t");
      for (const std::string& cond : std::vector<std::string>{
               std::string(), "y > " + y, "y >= " + y + " AND frame BETWEEN 10 AND 50", "y < " + y_all,
               "x > 0 AND z <= 0", "name = 'kick_bandai' AND frame = 40", std::string("frame = 33"),
               "frame BETWEEN 120 AND 260 AND y > " + y_all, "name = 'long_cmu' AND frame >= 127 AND y < " + y_all}) {
        expect_same(db, joint, cond);
      }
    }
  }
}

// Every node's quantised box holds all its positions (a search decoding a
// block checks that, failing with "does not hold its positions"), and the
// extreme positions of each node are found by bounds equal to them.
TEST(LibrarySearch, QuantisedNodeBoxesHoldEveryPosition) {
  for (const std::string& options : std::vector<std::string>{std::string(), std::string("{\"lossless\":true}")}) {
    Db db(fill("quantised", options));
    const int nodes =
        std::stoi(db.one("SELECT max(n) FROM (SELECT (SELECT count(*) FROM motion_joints(lib.motion)) AS n FROM lib)"));
    ASSERT_GT(nodes, 20);
    for (int n = 0; n < nodes; ++n) {
      const std::string joint = std::to_string(n);
      expect_same(db, joint, "");
      for (const char* axis : {"x", "y", "z"}) {
        // The extremes as values (SQLite's printf does not give every double's digits back).
        const std::string of = std::string(axis) + ") FROM lib, motion_trajectory(lib.motion, " + joint +
                               ") t WHERE (SELECT count(*) FROM motion_joints(lib.motion)) > " + joint + ")";
        const std::string hi = std::string(axis) + " >= (SELECT max(t." + of;
        const std::string lo = std::string(axis) + " <= (SELECT min(t." + of;
        expect_same(db, joint, hi);
        expect_same(db, joint, lo);
        EXPECT_FALSE(query(db, searched(joint, hi)).empty()) << joint << " " << hi;
        EXPECT_FALSE(query(db, searched(joint, lo)).empty()) << joint << " " << lo;
      }
    }
  }
}

TEST(LibrarySearch, SelfJoinAboveTheHead) {
  Db db(fill("join"));
  const std::string join =
      "SELECT a.name, a.frame FROM motion_search('lib', 'Hips') a JOIN motion_search('lib', 0) b "
      "ON b.name = a.name AND b.frame = a.frame WHERE a.y >= b.y AND a.x > b.x - 1 ORDER BY 1, 2";
  const std::string brute_join =
      "SELECT lib.name, a.frame FROM lib, motion_trajectory(lib.motion, 'Hips') a, motion_trajectory(lib.motion, 0) b "
      "WHERE b.frame = a.frame AND a.y >= b.y AND a.x > b.x - 1 ORDER BY 1, 2";
  const Rows s = query(db, join);
  EXPECT_FALSE(s.empty());
  EXPECT_EQ(s, query(db, brute_join));
}

TEST(LibrarySearch, WritesAndRollbackKeepTheIndexInStep) {
  Db db(fill("writes"));
  const std::string kick =
      motion::format_bvh(motion::synth_clip(motion::SynthStyle::kBandai, motion::SynthAction::kDance, 40));
  db.rows("UPDATE lib SET motion = ?1 WHERE name = 'kick_bandai'", {kick});
  expect_integrity(db);
  EXPECT_EQ(db.exec("UPDATE lib SET rowid = 77 WHERE name = 'walk_cmu'"), "");
  expect_integrity(db);
  EXPECT_EQ(db.exec("DELETE FROM lib WHERE name = 'dance_bandai'"), "");
  expect_integrity(db);
  EXPECT_EQ(db.exec("UPDATE lib SET name = 'renamed' WHERE name = 'walk_bandai'"), "");
  expect_integrity(db);
  expect_same(db, "'Hips'", "y > 90");
  expect_same(db, "3", "");
  const Rows before = query(db, searched("'Hips'", ""));
  ASSERT_EQ(db.exec("BEGIN"), "");
  db.rows("INSERT INTO lib(name, motion) VALUES('new', ?1)", {kick});
  EXPECT_EQ(db.exec("DELETE FROM lib WHERE name = 'renamed'"), "");
  EXPECT_EQ(db.exec("UPDATE lib SET rowid = 99 WHERE name = 'walk_cmu'"), "");
  expect_integrity(db);
  ASSERT_EQ(db.exec("ROLLBACK"), "");
  expect_integrity(db);
  EXPECT_EQ(query(db, searched("'Hips'", "")), before);
  // A failing INSERT (a name taken) leaves no boxes behind.
  std::string error;
  db.rows("INSERT INTO lib(name, motion) VALUES('walk_cmu', ?1)", {kick}, nullptr, &error);
  EXPECT_NE(error.find("already in lib"), std::string::npos) << error;
  expect_integrity(db);
}

// Each write of the index, inside a transaction, leaves no statement of its own
// running (the R*Tree's node blob closed, library_boxes.h release_rtree): a
// sqlite3_interrupt then stops only what runs, and the connection goes on.
TEST(LibrarySearch, InterruptsAfterIndexWritesDoNotStick) {
  Db db(fill("interrupt"));
  const std::string kick =
      motion::format_bvh(motion::synth_clip(motion::SynthStyle::kBandai, motion::SynthAction::kKick, 40));
  const std::vector<std::string> writes = {"UPDATE lib SET rowid = 50 WHERE name = 'walk_cmu'",
                                           "DELETE FROM lib WHERE name = 'dance_bandai'",
                                           "INSERT INTO lib(lib) VALUES('rebuild')", "INSERT"};
  for (const std::string& write : writes) {
    ASSERT_EQ(db.exec("BEGIN"), "");
    if (write == "INSERT") {
      db.rows("INSERT INTO lib(name, motion) VALUES('new', ?1)", {kick});
    } else {
      ASSERT_EQ(db.exec(write), "") << write;
    }
    sqlite3_interrupt(db.get());  // nothing runs: a no-op
    EXPECT_EQ(db.one("SELECT count(*) > 0 FROM lib"), "1") << write;
    EXPECT_EQ(db.exec("COMMIT"), "") << write;
  }
  expect_integrity(db);
}

TEST(LibrarySearch, TablesWithoutIndexAnswerByBruteForceUntilRebuilt) {
  Db db(fill("old"));
  const Rows indexed = query(db, searched("'Hips'", "y > 80"));
  ASSERT_EQ(db.exec("DROP TABLE lib_bbox; DROP TABLE lib_boxclip; DROP TABLE lib_skeleton;"), "");
  EXPECT_EQ(query(db, searched("'Hips'", "y > 80")), indexed);
  expect_same(db, "'Hips'", "name = 'walk_cmu' AND frame < 50");
  expect_integrity(db);  // nothing to check
  // Writes to such a table keep working without an index.
  EXPECT_EQ(db.exec("DELETE FROM lib WHERE name = 'dance_bandai'"), "");
  ASSERT_EQ(db.exec("INSERT INTO lib(lib) VALUES('rebuild')"), "");
  expect_integrity(db);
  expect_same(db, "'Hips'", "y > 80");
  ASSERT_EQ(db.exec("INSERT INTO lib(lib) VALUES('rebuild')"), "");  // again, over a present index
  expect_integrity(db);
  EXPECT_NE(db.exec("INSERT INTO lib(lib) VALUES('optimize')").find("unknown command 'optimize'"), std::string::npos);
}

TEST(LibrarySearch, GoldenLibraryAnswersBeforeAndAfterRebuild) {
  const fs::path golden = fs::path(MOTION_SOURCE_DIR) / "tests" / "data" / "golden_library" / "library_v1.db";
  const std::string copy = temp_db("golden");
  fs::copy_file(golden, copy, fs::copy_options::overwrite_existing);
  Db db(copy);
  const std::string clips = db.one("SELECT count(*) FROM lib");
  ASSERT_NE(clips, "0");
  for (const std::string& cond :
       std::vector<std::string>{std::string(), std::string("y > 60"), std::string("frame = 3")}) {
    expect_same(db, "0", cond);
  }
  ASSERT_EQ(db.exec("INSERT INTO lib(lib) VALUES('rebuild')"), "");
  expect_integrity(db);
  for (const std::string& cond :
       std::vector<std::string>{std::string(), std::string("y > 60"), std::string("frame = 3")}) {
    expect_same(db, "0", cond);
  }
}

TEST(LibrarySearch, BadArgumentsNameTheArgument) {
  Db db(fill("bad"));
  ASSERT_EQ(db.exec("CREATE TABLE plain(a)"), "");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"SELECT * FROM motion_search('nope', 'Hips')", "library: no motion_library table named 'nope'"},
      {"SELECT * FROM motion_search('plain', 'Hips')", "library: no motion_library table named 'plain'"},
      {"SELECT * FROM motion_search(42, 'Hips')", "library must be the name of a motion_library table (TEXT)"},
      {"SELECT * FROM motion_search('lib', 'Tail')", "joint: no clip of lib has a joint named 'Tail'"},
      {"SELECT * FROM motion_search('lib', 4000)", "joint: no clip of lib has a joint index 4000"},
      {"SELECT * FROM motion_search('lib', 1.5)", "joint must be a joint name (TEXT) or a node index (INTEGER)"},
      {"SELECT * FROM motion_search('lib')", "missing argument joint"},
  };
  for (const auto& [sql, message] : cases) {
    std::string error;
    query(db, sql, &error);
    EXPECT_NE(error.find(message), std::string::npos) << sql << ": " << error;
  }
}

// After a rebuild, `damage` (SQL) run on the index: what integrity-check then says.
std::string damaged_check(Db& db, const std::string& damage) {
  EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('rebuild')"), "");
  EXPECT_EQ(db.exec(damage), "") << damage;
  return db.exec("INSERT INTO lib(lib) VALUES('integrity-check')");
}

// The error of motion_search('lib', joint) WHERE cond.
std::string search_error(Db& db, const std::string& joint, const std::string& cond) {
  std::string error;
  query(db, searched(joint, cond), &error);
  return error;
}

TEST(LibrarySearch, DamagedIndexRowsAreReported) {
  Db db(fill("damaged"));
  // The box of kick_bandai's frames 0..69 (its one block).
  const std::string id = db.one(
      "SELECT b.id FROM lib_bbox b JOIN lib_clip c ON c.id = b.id >> 20 WHERE c.name = 'kick_bandai' AND "
      "(b.id & 1048575) = 0");
  ASSERT_NE(id, "");
  const std::string kick = "name = 'kick_bandai'";
  // A body box made smaller than its positions.
  std::string error = damaged_check(db, "UPDATE lib_bbox SET y1 = y0 WHERE id = " + id);
  EXPECT_NE(error.find("clip 'kick_bandai': the boxes of frames 0..69 differ from the stream"), std::string::npos)
      << error;
  EXPECT_NE(search_error(db, "0", kick).find("does not hold its positions"), std::string::npos);
  EXPECT_NE(search_error(db, "0", "").find("the spatial index is damaged"), std::string::npos);
  // The quantised node boxes zeroed (each node's box shrunk to the body box's low corner), or cut short.
  error = damaged_check(db, "UPDATE lib_bbox SET nodes = zeroblob(length(nodes)) WHERE id = " + id);
  EXPECT_NE(error.find("the boxes of frames 0..69 differ from the stream"), std::string::npos) << error;
  EXPECT_NE(search_error(db, "'Hips'", kick).find("does not hold its positions"), std::string::npos);
  ASSERT_EQ(db.exec("UPDATE lib_bbox SET nodes = x'00' WHERE id = " + id), "");
  EXPECT_NE(search_error(db, "'Hips'", "").find("is not one of its blocks' boxes"), std::string::npos);
  // A box row deleted.
  error = damaged_check(db, "DELETE FROM lib_bbox WHERE id = " + id);
  EXPECT_NE(error.find("the boxes of frames 0..69 are missing"), std::string::npos) << error;
  EXPECT_NE(search_error(db, "0", kick).find("is missing"), std::string::npos);
  // A stray box.
  error = damaged_check(db, "INSERT INTO lib_bbox VALUES(999 << 20, 0, 1, 0, 1, 0, 1, x'00')");
  EXPECT_NE(error.find("boxes, the streams make"), std::string::npos) << error;
  // An index row that no longer describes its stream, or is not a valid one.
  error = damaged_check(db,
                        "UPDATE lib_boxclip SET header = header + 1 WHERE clip = (SELECT rowid FROM lib WHERE name = "
                        "'walk_cmu')");
  EXPECT_NE(error.find("clip 'walk_cmu': its index row does not describe its stream"), std::string::npos) << error;
  EXPECT_NE(search_error(db, "0", "name = 'walk_cmu'").find("its index row does not describe its stream"),
            std::string::npos);
  error = damaged_check(db, "UPDATE lib_boxclip SET bits = 3");
  EXPECT_NE(error.find("its index row does not describe its stream"), std::string::npos) << error;
  EXPECT_NE(search_error(db, "0", "").find("is not a valid one"), std::string::npos);
}

// The corpus, when this machine has it: one clip of each collection.
TEST(LibrarySearch, CorpusSameRowsAsBruteForce) {
  const fs::path corpus = MOTION_CORPUS_DIR;
  if (!fs::exists(corpus)) GTEST_SKIP() << "no corpus at " << corpus;
  Db db(temp_db("corpus"));
  ASSERT_EQ(db.exec("CREATE VIRTUAL TABLE lib USING motion_library(name TEXT)"), "");
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(corpus)) {
    if (e.path().extension() != ".bvh" || n >= 3) continue;
    if (fs::file_size(e.path()) > 300000) continue;
    std::ifstream in(e.path(), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    db.rows("INSERT INTO lib(name, motion) VALUES(?1, ?2)", {e.path().filename().string() + std::to_string(n), text});
    ++n;
  }
  ASSERT_GT(n, 0);
  expect_integrity(db);
  for (const std::string& joint : std::vector<std::string>{std::string("0"), std::string("7"), std::string("12")}) {
    const std::string y = db.one("SELECT printf('%.17g', t.y) FROM lib, motion_trajectory(lib.motion, " + joint +
                                 ") t ORDER BY t.y DESC LIMIT 1 OFFSET 200");
    expect_same(db, joint, "y > " + y);
    expect_same(db, joint, "frame BETWEEN 40 AND 90 AND x < 0");
  }
}

}  // namespace
