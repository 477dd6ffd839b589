// Shared skeletons in motion_library (extension/library_models.h, docs/library.md
// "Shared skeletons"): one <table>_model row per distinct skeleton section,
// header rows that refer to it, complete streams handed out, reference counts
// kept through writes and rollbacks, damage reported, and a read of many clips
// fetching each skeleton once.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <string>
#include <vector>

#include "library_test_db.h"
#include "motion/bvh.h"
#include "motion/codec.h"
#include "motion/synth.h"

namespace {

using motion_test::Db;
using motion_test::temp_db;

// The four builtin clips (one on a CMU-style skeleton, three on one Bandai-style skeleton) at a lossy bound.
void insert_clips(Db& db) {
  for (const motion::SynthClip& c : motion::builtin_clips()) {
    db.rows("INSERT INTO lib(name, motion) VALUES(?1, ?2)", {c.name, motion::format_bvh(c.clip)});
  }
}

void fill(Db& db) {
  ASSERT_EQ(db.exec("CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, "
                    "options='{\"codec\":\"fkbc\",\"max_error\":0.5,\"segment\":32}')"),
            "");
  insert_clips(db);
}

std::string models(Db& db) { return db.one("SELECT group_concat(id || ':' || refs, ' ') FROM lib_model"); }

// The statements of the connection that read a shared skeleton, counted as they start.
int model_reads = 0;
int count_model_reads(unsigned, void*, void* stmt, void*) {
  const char* sql = sqlite3_sql(static_cast<sqlite3_stmt*>(stmt));
  if (sql && std::string(sql).find("_model\" WHERE id = ?1") != std::string::npos) ++model_reads;
  return 0;
}

TEST(LibraryModels, ClipsOfOneSkeletonShareOneRow) {
  Db db(temp_db("models_share"));
  fill(db);
  EXPECT_EQ(db.one("SELECT count(*) FROM lib_model"), "2");
  EXPECT_EQ(db.one("SELECT group_concat(refs) FROM (SELECT refs FROM lib_model ORDER BY refs)"), "1,3");
  // Each header row is its stream's header less the skeleton section, plus the 8-byte reference.
  for (const motion::SynthClip& c : motion::builtin_clips()) {
    const std::vector<std::uint8_t> stream = db.blob("SELECT motion FROM lib WHERE name = ?1", {c.name});
    motion::StatusOr<motion::StreamInfo> info = motion::read_stream_info(stream.data(), stream.size());
    ASSERT_TRUE(info.ok()) << info.status().message();
    EXPECT_GT(info->skeleton_bytes, 100u) << c.name;
    const std::string row = db.one(
        "SELECT length(data) FROM lib_chunk WHERE id = (SELECT rowid FROM lib WHERE name = ?1) * 67108864", {c.name});
    EXPECT_EQ(row, std::to_string(info->header_bytes - info->skeleton_bytes + 8)) << c.name;
    // `motion` is the complete stream: the very bytes motion_encode makes of the clip.
    const std::vector<std::uint8_t> encoded =
        db.blob("SELECT motion_encode(?1, '{\"codec\":\"fkbc\",\"max_error\":0.5,\"segment\":32}')",
                {motion::format_bvh(c.clip)});
    EXPECT_EQ(stream, encoded) << c.name;
  }
  EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('integrity-check')"), "");
  EXPECT_EQ(db.one("PRAGMA integrity_check"), "ok");
}

TEST(LibraryModels, WritesAndRollbacksKeepTheCounts) {
  Db db(temp_db("models_counts"));
  fill(db);
  const std::string before = models(db);
  ASSERT_EQ(db.exec("BEGIN; DELETE FROM lib WHERE name LIKE '%bandai'"), "");
  EXPECT_EQ(db.one("SELECT count(*) FROM lib_model"), "1");  // the Bandai skeleton went with its last clip
  ASSERT_EQ(db.exec("ROLLBACK"), "");
  EXPECT_EQ(models(db), before);
  EXPECT_EQ(db.one("SELECT frames FROM lib WHERE name = 'dance_bandai'"), "300");
  // A new stream of the other skeleton moves the reference.
  db.rows("UPDATE lib SET motion = (SELECT motion FROM lib WHERE name = 'walk_cmu') WHERE name = 'kick_bandai'");
  EXPECT_EQ(db.one("SELECT group_concat(refs) FROM (SELECT refs FROM lib_model ORDER BY refs)"), "2,2");
  // A rowid change keeps it.
  ASSERT_EQ(db.exec("UPDATE lib SET rowid = 99 WHERE name = 'walk_bandai'"), "");
  EXPECT_EQ(db.one("SELECT frames FROM lib WHERE rowid = 99"), "120");
  ASSERT_EQ(db.exec("DELETE FROM lib WHERE name = 'walk_cmu'"), "");
  EXPECT_EQ(db.one("SELECT group_concat(refs) FROM (SELECT refs FROM lib_model ORDER BY refs)"), "1,2");
  EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('integrity-check')"), "");
  ASSERT_EQ(db.exec("DELETE FROM lib"), "");
  EXPECT_EQ(db.one("SELECT count(*) FROM lib_model"), "0");
  // Rename and drop take the table along.
  insert_clips(db);
  ASSERT_EQ(db.exec("ALTER TABLE lib RENAME TO lib2"), "");
  EXPECT_EQ(db.one("SELECT count(*) FROM lib2_model"), "2");
  EXPECT_EQ(db.one("SELECT frames FROM lib2 WHERE name = 'kick_bandai'"), "66");
  ASSERT_EQ(db.exec("DROP TABLE lib2"), "");
  EXPECT_EQ(db.one("SELECT count(*) FROM sqlite_schema"), "0");
}

TEST(LibraryModels, DamageIsReportedNeverDecoded) {
  Db db(temp_db("models_damage"));
  fill(db);
  const std::string id = db.one("SELECT id FROM lib_model WHERE refs = 3");
  // A changed byte of the shared skeleton fails every clip that uses it (the header's CRC covers it).
  ASSERT_EQ(db.exec("UPDATE lib_model SET data = CAST(substr(data, 1, 40) || x'00' || substr(data, 42) AS BLOB) "
                    "WHERE id = " +
                    id),
            "");
  std::string error;
  db.rows("SELECT length(bvh) FROM lib WHERE name = 'dance_bandai'", {}, nullptr, &error);
  EXPECT_NE(error.find("clip 'dance_bandai'"), std::string::npos) << error;
  EXPECT_EQ(db.one("SELECT frames FROM lib WHERE name = 'walk_cmu'"), "480");
  EXPECT_NE(db.one("SELECT length(motion) FROM lib WHERE name = 'walk_cmu'"), "NULL");
  // A missing one says so.
  ASSERT_EQ(db.exec("DELETE FROM lib_model WHERE id = " + id), "");
  error.clear();
  db.rows("SELECT length(motion) FROM lib WHERE name = 'walk_bandai'", {}, nullptr, &error);
  EXPECT_NE(error.find("clip 'walk_bandai': its shared skeleton (row " + id + " of lib_model) is missing"),
            std::string::npos)
      << error;
  EXPECT_NE(db.exec("INSERT INTO lib(lib) VALUES('integrity-check')").find("clip 'walk_bandai'"), std::string::npos);
  // A clip whose skeleton is gone can still be deleted.
  ASSERT_EQ(db.exec("DELETE FROM lib WHERE name LIKE '%bandai'"), "");
  EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('integrity-check')"), "");
  // A count changed by hand: integrity-check reports it, rebuild corrects it.
  ASSERT_EQ(db.exec("UPDATE lib_model SET refs = 7"), "");
  EXPECT_NE(
      db.exec("INSERT INTO lib(lib) VALUES('integrity-check')").find("counts 7 references, the header rows make 1"),
      std::string::npos);
  ASSERT_EQ(db.exec("INSERT INTO lib(lib) VALUES('rebuild')"), "");
  EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('integrity-check')"), "");
  EXPECT_EQ(db.one("SELECT refs FROM lib_model"), "1");
}

TEST(LibraryModels, AReadOfManyClipsFetchesEachSkeletonOnce) {
  Db db(temp_db("models_once"));
  fill(db);
  sqlite3_trace_v2(db.get(), SQLITE_TRACE_STMT, count_model_reads, nullptr);
  model_reads = 0;
  EXPECT_EQ(db.one("SELECT count(length(clip)) FROM lib WHERE level = 2"), "4");
  EXPECT_EQ(model_reads, 2);  // two skeletons for four clips
  // Each statement reads afresh.
  model_reads = 0;
  EXPECT_EQ(db.one("SELECT count(length(bvh)) FROM lib WHERE level = 1"), "4");
  EXPECT_EQ(model_reads, 2);
  sqlite3_trace_v2(db.get(), 0, nullptr, nullptr);
}

}  // namespace
