// A golden motion_library file (docs/library.md, "What a read guarantees"):
// tests/data/golden_library/library_v1.db is a library written by an earlier
// version of the extension from the project's own synthetic motion, and
// MANIFEST the FNV-1a hash of the answer to each of a list of queries that
// reads every column of every clip (whole, frame ranges, levels, joints), as
// the version that wrote it answered them. Every later version must open the
// file and give the same answers: a failure here means an old library no
// longer reads as it did.
//
// `MOTION_GOLDEN_WRITE=1 library_golden_test` writes the file when it is
// missing and the MANIFEST lines of queries that have none (never replaces one).
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "library_test_db.h"
#include "motion/bvh.h"
#include "motion/codec.h"
#include "motion/metrics.h"
#include "motion/synth.h"
#include "shared/library_hash.h"

namespace {

namespace fs = std::filesystem;
using motion_test::Db;

const fs::path kDir = fs::path(MOTION_SOURCE_DIR) / "tests" / "data" / "golden_library";
// library_v1.db: written at commit 690e3f0, before the digest column (issue 19)
// and the shared skeletons (issue 13); library_v2.db: with both (commit 6d0c376).
const char* const kFile = "library_v1.db";
const char* const kFiles[] = {"library_v1.db", "library_v2.db"};

// The clips of library_v1.db: a stream BLOB per codec and mode (motion_encode
// with `options`), and one BVH text inserted with the table's options (options nullptr).
const motion_test::SynthRecipe kRecipes[] = {
    {"spblf_lossless", motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 40,
     R"({"codec":"spblf","lossless":true,"segment":16})"},
    {"spblf_step", motion::SynthStyle::kBandai, motion::SynthAction::kKick, 40,
     R"({"codec":"spblf","step":0.5,"segment":16})"},
    {"ikbp_lossless", motion::SynthStyle::kBandai, motion::SynthAction::kKick, 40,
     R"({"codec":"ikbp","lossless":true,"segment":16})"},
    {"ikbp_max_error", motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 48,
     R"({"codec":"ikbp","max_error":0.2,"segment":16})"},
    {"ibkf_step", motion::SynthStyle::kBandai, motion::SynthAction::kDance, 40,
     R"({"codec":"ibkf","step":0.5,"segment":16})"},
    {"fkbc_step", motion::SynthStyle::kBandai, motion::SynthAction::kWalk, 48,
     R"({"codec":"fkbc","step":0.5,"segment":16})"},
    {"dwt_step", motion::SynthStyle::kBandai, motion::SynthAction::kKick, 48,
     R"({"codec":"dwt","step":0.5,"segment":16})"},
    {"table_default", motion::SynthStyle::kBandai, motion::SynthAction::kWalk, 40, nullptr},
};

const char* const kCreate =
    R"(CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, style TEXT, options='{"segment":16}'))";

// Every query of the manifest: each column of each clip, whole, over frame
// ranges, at levels, for joints, and the scans.
std::vector<std::string> queries() {
  std::vector<std::string> out = {
      "SELECT rowid, name, style, frames, frame_time, codec, mode, levels, bytes, hash FROM lib",
      "SELECT * FROM lib ORDER BY rowid DESC",
      "SELECT name, length(clip) FROM lib WHERE level = 1 AND mode <> 'max_error'",
  };
  for (const motion_test::SynthRecipe& r : kRecipes) {
    const std::string at = std::string(" FROM lib WHERE name = '") + r.name + "'";
    out.push_back("SELECT rowid, name, style, frames, frame_time, codec, mode, levels, bytes, hash" + at);
    out.push_back("SELECT level, from_frame, to_frame, joint" + at + " AND level = 1 AND joint = 'Head'");
    out.push_back("SELECT name FROM lib WHERE hash = (SELECT hash" + at + ")");
    out.push_back("SELECT motion" + at);
    for (const char* column : {"clip", "bvh"}) {
      const std::string c = std::string("SELECT ") + column + at;
      out.push_back(c);
      out.push_back(c + " AND level = 1");
      out.push_back(c + " AND level = 2");
      out.push_back(c + " AND from_frame = 5 AND to_frame = 30");
      out.push_back(c + " AND from_frame = 17");
      out.push_back(c + " AND level = 1 AND from_frame = 3 AND to_frame = 30");
    }
    const std::string t = "SELECT trajectory" + at;
    out.push_back(t + " AND joint = 'Head'");
    out.push_back(t + " AND joint = 'Head_end'");
    out.push_back(t + " AND joint = 3 AND from_frame = 5 AND to_frame = 30");
    out.push_back(t + " AND joint = 'Head_end' AND from_frame = 17");
    out.push_back(t + " AND joint = 'Hips' AND level = 1");
  }
  return out;
}

// FNV-1a of every row's every column: its type, then its text or bytes.
std::string answer_hash(sqlite3* db, const std::string& sql, std::string* error) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
    *error = sqlite3_errmsg(db);
    return "";
  }
  std::uint64_t h = motion::library::kFnvOffsetBasis;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    for (int i = 0; i < sqlite3_column_count(s); ++i) {
      const int type = sqlite3_column_type(s, i);
      const char t = static_cast<char>('0' + type);
      h = motion::library::content_hash(&t, 1, h);
      const void* p = type == SQLITE_BLOB ? sqlite3_column_blob(s, i) : sqlite3_column_text(s, i);
      h = motion::library::content_hash(p, static_cast<std::size_t>(sqlite3_column_bytes(s, i)), h);
    }
    const char row_end = '\n';
    h = motion::library::content_hash(&row_end, 1, h);
  }
  if (rc != SQLITE_DONE) *error = sqlite3_errmsg(db);
  sqlite3_finalize(s);
  std::ostringstream out;
  out << std::hex << h;
  return out.str();
}

// Whether query `q` reads the clip column of a max-error stream at a level or
// over frames that the stream does not store as such (docs/library.md): its
// answer is an encode of the part at the stream's bound, made by the reading
// version's encoder, so a later encoder (a faster bound search, say) may give
// other bytes. Such answers have no MANIFEST line: they are checked by what
// they guarantee (reencode_holds_the_bound).
const char* const kClipQuery = "SELECT clip FROM lib WHERE name = '";

// The clip a kClipQuery query names.
std::string clip_name_of(const std::string& q) {
  const std::size_t at = std::strlen(kClipQuery);
  return q.substr(at, q.find('\'', at) - at);
}

bool is_bound_reencode(sqlite3* db, const std::string& q) {
  if (q.rfind(kClipQuery, 0) != 0) return false;
  const std::string name = clip_name_of(q);
  const bool range = q.find("from_frame") != std::string::npos;
  const bool level = q.find("level = ") != std::string::npos;
  if (!range && !level) return false;
  std::string error;
  const auto facts = motion_test::select(db, "SELECT mode, levels FROM lib WHERE name = ?1", {name}, &error);
  EXPECT_EQ(error, "") << q;
  if (facts.size() != 1 || facts[0][0] != "max_error") return false;
  return range || facts[0][1] == "0";  // a level of a progressive stream is its stored preview
}

// The answer of such a query is a stream of the source's codec, segment
// length, levels and damping, at the source's bound and shell, whose decode is
// within the bound of the `bvh` of the same part (which MANIFEST checks exactly).
void reencode_holds_the_bound(sqlite3* db, const std::string& q, const std::string& what) {
  const std::string name = clip_name_of(q);
  const std::string where = q.substr(std::string("SELECT clip").size());
  const motion_test::Bytes clip = motion_test::bytes_of(motion_test::one(db, q, {}, what));
  const motion_test::Bytes source =
      motion_test::bytes_of(motion_test::one(db, "SELECT motion FROM lib WHERE name = ?1", {name}, what));
  motion::StatusOr<motion::StreamInfo> got = motion::read_stream_info(clip.data(), clip.size());
  motion::StatusOr<motion::StreamInfo> src = motion::read_stream_info(source.data(), source.size());
  ASSERT_TRUE(got.ok() && src.ok()) << what << ": " << q;
  EXPECT_EQ(got->codec, src->codec) << what << ": " << q;
  EXPECT_EQ(got->mode, motion::CodingMode::kMaxError) << what << ": " << q;
  EXPECT_EQ(got->max_error, src->max_error) << what << ": " << q;
  EXPECT_EQ(got->shell, src->shell) << what << ": " << q;
  EXPECT_EQ(got->segment_frames, src->segment_frames) << what << ": " << q;
  EXPECT_EQ(got->levels, src->levels) << what << ": " << q;
  EXPECT_EQ(got->lambda, src->lambda) << what << ": " << q;
  motion::StatusOr<motion::Clip> part = motion::parse_bvh(motion_test::one(db, "SELECT bvh" + where, {}, what), what);
  motion::StatusOr<motion::Clip> back = motion::decode_stream(clip.data(), clip.size());
  ASSERT_TRUE(part.ok() && back.ok()) << what << ": " << q;
  EXPECT_EQ(back->frames, part->frames) << what << ": " << q;
  EXPECT_EQ(back->frame_time, part->frame_time) << what << ": " << q;
  motion::StatusOr<motion::ErrorReport> e = motion::compare_clips(*part, *back, src->shell);
  ASSERT_TRUE(e.ok()) << what << ": " << q << ": " << e.status().message();
  EXPECT_LE(e->max_position_error, src->max_error) << what << ": " << q;
  EXPECT_LE(e->max_shell_error, src->max_error) << what << ": " << q;
}

// query -> hash, from MANIFEST's lines "FILE HASH QUERY" of `file`.
std::map<std::string, std::string> manifest(const std::string& want = kFile) {
  std::map<std::string, std::string> out;
  std::ifstream in(kDir / "MANIFEST");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string file, hash;
    fields >> file >> hash;
    const std::string& wanted = want;
    std::string query;
    std::getline(fields >> std::ws, query);
    if (file == wanted) out[query] = hash;
  }
  return out;
}

void write_library(const fs::path& path) {
  Db db(path.string());
  ASSERT_EQ(db.exec("PRAGMA page_size = 1024"), "");
  ASSERT_EQ(db.exec(kCreate), "");
  for (const motion_test::SynthRecipe& r : kRecipes) {
    const std::string bvh = r.bvh();
    std::string error;
    if (r.options) {
      db.rows("INSERT INTO lib(name, style, motion) VALUES(?1, ?3, motion_encode(?2, ?3))", {r.name, bvh, r.options},
              nullptr, &error);
    } else {
      db.rows("INSERT INTO lib(name, style, motion) VALUES(?1, 'text', ?2)", {r.name, bvh}, nullptr, &error);
    }
    ASSERT_EQ(error, "") << r.name;
  }
  ASSERT_EQ(db.exec("VACUUM"), "");
}

// A scratch copy of a golden file: reads never touch the repository's.
std::string golden_copy(const std::string& name, const std::string& file = kFile) {
  const std::string copy = motion_test::temp_db(name);
  fs::copy_file(kDir / file, copy, fs::copy_options::overwrite_existing);
  return copy;
}

class LibraryGoldenFile : public ::testing::TestWithParam<const char*> {};

TEST_P(LibraryGoldenFile, AnswersEveryQueryAsItDid) {
  const std::string file = GetParam();
  const bool write = std::getenv("MOTION_GOLDEN_WRITE") != nullptr;
  if (write && !fs::exists(kDir / file)) {
    fs::create_directories(kDir);
    write_library(kDir / file);
  }
  ASSERT_TRUE(fs::exists(kDir / file)) << (kDir / file) << " is missing (MOTION_GOLDEN_WRITE=1 writes it)";
  std::map<std::string, std::string> expected = manifest(file);
  Db db(golden_copy("golden", file));
  std::ofstream add;
  if (write) add.open(kDir / "MANIFEST", std::ios::app);
  int checked = 0;
  int added = 0;
  for (const std::string& q : queries()) {
    if (is_bound_reencode(db.get(), q)) {
      reencode_holds_the_bound(db.get(), q, "golden");
      ++checked;
      continue;
    }
    std::string error;
    const std::string hash = answer_hash(db.get(), q, &error);
    EXPECT_EQ(error, "") << q;
    const auto it = expected.find(q);
    if (it == expected.end()) {
      if (write && error.empty()) {
        add << file << " " << hash << " " << q << "\n";
        ++added;
        continue;
      }
      ADD_FAILURE() << "no MANIFEST line for: " << q;
      continue;
    }
    EXPECT_EQ(hash, it->second) << q;
    ++checked;
    expected.erase(it);
  }
  // Every line of the manifest is a query of this test: none is dropped silently.
  for (const auto& [q, hash] : expected) ADD_FAILURE() << "MANIFEST line without its query: " << q;
  EXPECT_GT(checked + added, 100);
}

INSTANTIATE_TEST_SUITE_P(LibraryGolden, LibraryGoldenFile, ::testing::ValuesIn(kFiles),
                         [](const ::testing::TestParamInfo<const char*>& param) {
                           std::string name = param.param;
                           return name.substr(0, name.find('.'));
                         });

// library_v2.db keeps its skeletons shared: two rows for its eight clips (CMU- and Bandai-style).
TEST(LibraryGolden, SharedSkeletonLibraryKeepsOneRowPerSkeleton) {
  Db db(golden_copy("golden-v2", "library_v2.db"));
  EXPECT_EQ(db.one("SELECT group_concat(refs) FROM (SELECT refs FROM lib_model ORDER BY refs)"), "2,6");
  EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('integrity-check')"), "");
}

// Each MANIFEST answer from `db` (the golden file or a copy of its clips).
void expect_manifest_answers(sqlite3* db, const std::string& what) {
  for (const std::string& q : queries()) {
    if (is_bound_reencode(db, q)) reencode_holds_the_bound(db, q, what);
  }
  for (const auto& [q, hash] : manifest()) {
    std::string error;
    EXPECT_EQ(answer_hash(db, q, &error), hash) << what << ": " << q;
    EXPECT_EQ(error, "") << what << ": " << q;
  }
}

// A library written before the digest column (issue 19, finding 3) reads
// checking the facts of its clip rows: an edited fact, or rows swapped between
// clips of other facts, fail every stream read of those clips. Clips inserted
// into it later are stored and read the same way, and nothing is added to its schema.
TEST(LibraryGolden, OldLibraryChecksTheFactsOfEveryRead) {
  Db db(golden_copy("golden-facts"));
  ASSERT_EQ(db.one("SELECT count(*) FROM pragma_table_info('lib_clip') WHERE name = 'digest'"), "0");
  const std::string read = "SELECT length(bvh) FROM lib WHERE name = ";
  EXPECT_EQ(db.exec("UPDATE lib_clip SET frames = frames + 1 WHERE name = 'spblf_step'"), "");
  EXPECT_NE(
      db.exec(read + "'spblf_step'").find("clip 'spblf_step': the clip row's frames is 41, its stream header's 40"),
      std::string::npos)
      << db.exec(read + "'spblf_step'");
  EXPECT_EQ(db.exec("UPDATE lib_clip SET frames = frames - 1 WHERE name = 'spblf_step'"), "");
  EXPECT_EQ(db.exec(read + "'spblf_step'"), "");
  // The headers of two clips swapped (their facts differ): both fail.
  const std::string a = db.one("SELECT rowid FROM lib WHERE name = 'fkbc_step'");
  const std::string b = db.one("SELECT rowid FROM lib WHERE name = 'dwt_step'");
  for (const auto& [from, to] : {std::pair(a, std::string("99")), std::pair(b, a), std::pair(std::string("99"), b)}) {
    ASSERT_EQ(db.exec("UPDATE lib_chunk SET id = " + to + " << 26 WHERE id = " + from + " << 26"), "");
  }
  EXPECT_NE(db.exec(read + "'fkbc_step'").find("clip 'fkbc_step': the clip row's"), std::string::npos);
  EXPECT_NE(db.exec(read + "'dwt_step'").find("clip 'dwt_step': the clip row's"), std::string::npos);
  // A new clip in the old table.
  const std::string bvh = motion_test::builtin_bvh("kick_bandai");
  std::string error;
  db.rows("INSERT INTO lib(name, motion) VALUES('new', ?1)", {bvh}, nullptr, &error);
  ASSERT_EQ(error, "");
  EXPECT_EQ(db.one("SELECT bvh = motion_decode(motion) FROM lib WHERE name = 'new'"), "1");
  EXPECT_EQ(db.one("SELECT count(*) FROM pragma_table_info('lib_clip') WHERE name = 'digest'"), "0");
}

// The upgrade of docs/library.md ("What a read guarantees"): the clips copied
// into a new table, which binds each with a digest, answer every query as the
// old table did.
TEST(LibraryGolden, UpgradeByCopyAnswersEveryQueryAsBefore) {
  Db db(golden_copy("golden-upgrade"));
  ASSERT_EQ(
      db.exec(R"(CREATE VIRTUAL TABLE lib_new USING motion_library(name TEXT, style TEXT, options='{"segment":16}');
                       INSERT INTO lib_new(rowid, name, style, hash, motion)
                         SELECT rowid, name, style, hash, motion FROM lib;
                       DROP TABLE lib;
                       ALTER TABLE lib_new RENAME TO lib;)"),
      "");
  EXPECT_EQ(db.one("SELECT count(*) FROM lib_clip WHERE length(digest) >= 8"), "8");
  expect_manifest_answers(db.get(), "upgraded");
}

}  // namespace
