// motion_nearest, the pose features of motion_library (<t>_pose) and
// motion_effectors (docs/pose.md, docs/sql.md, docs/library.md "Pose
// features"): end effectors are matched by geometry on the synthetic
// skeletons and the corpus's (and on renamed joints the same nodes); the
// search returns exactly the k nearest of a brute-force scan of the stored
// features, ties by name then frame; writes, rollbacks and the commands keep
// the features in step; bad arguments and damaged rows give clear errors.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "library_test_db.h"
#include "pose_feature.h"
#include "shared/library_hash.h"

namespace {

namespace fs = std::filesystem;
using motion_test::Db;
using motion_test::temp_db;
using Rows = std::vector<std::vector<std::string>>;
namespace pose = motion::sql::pose;

Rows query(Db& db, const std::string& sql, const std::vector<motion_test::Param>& params = {},
           std::string* error = nullptr) {
  std::string e;
  Rows r = motion_test::select(db.get(), sql, params, &e);
  if (error) {
    *error = e;
  } else {
    EXPECT_EQ(e, "") << sql;
  }
  return r;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

constexpr const char* kLossless = "{\"codec\":\"spblf\",\"lossless\":true}";

// Role -> node name, from motion_effectors of the BVH text encoded.
std::map<std::string, std::string> roles_of(Db& db, const std::string& bvh) {
  std::map<std::string, std::string> out;
  const Rows r = query(
      db, "SELECT key, value FROM json_each(motion_effectors(motion_encode(?1, '" + std::string(kLossless) + "')))",
      {bvh});
  for (const auto& row : r) out[row[0]] = row[1];
  return out;
}

bool has_any(const std::string& s, std::initializer_list<const char*> parts) {
  return std::any_of(parts.begin(), parts.end(), [&](const char* p) { return s.find(p) != std::string::npos; });
}

// The names say what the geometry found: a head, hands and feet, each on its side.
void expect_named_roles(const std::map<std::string, std::string>& r, const std::string& what) {
  ASSERT_EQ(r.size(), 7u) << what;
  EXPECT_TRUE(has_any(r.at("head"), {"Head"})) << what << ": " << r.at("head");
  EXPECT_TRUE(has_any(r.at("left_hand"), {"LeftHand", "Hand_L", "LFinger", "LThumb", "LeftFinger"}))
      << what << ": " << r.at("left_hand");
  EXPECT_TRUE(has_any(r.at("right_hand"), {"RightHand", "Hand_R", "RFinger", "RThumb", "RightFinger"}))
      << what << ": " << r.at("right_hand");
  EXPECT_TRUE(has_any(r.at("left_foot"), {"LeftToe", "LeftFoot", "Toes_L", "Foot_L"}))
      << what << ": " << r.at("left_foot");
  EXPECT_TRUE(has_any(r.at("right_foot"), {"RightToe", "RightFoot", "Toes_R", "Foot_R"}))
      << what << ": " << r.at("right_foot");
}

// The same BVH with every joint called j<k> (End Sites follow their joints' names).
std::string renamed(const std::string& bvh, std::map<std::string, std::string>* names) {
  // Line by line (not std::regex, whose inlined automaton trips g++ 12's -Wmaybe-uninitialized at -O2).
  std::string out;
  int k = 0;
  for (std::size_t at = 0; at < bvh.size();) {
    std::size_t end = bvh.find('\n', at);
    end = end == std::string::npos ? bvh.size() : end + 1;
    std::string line = bvh.substr(at, end - at);
    at = end;
    const std::size_t word = line.find_first_not_of(" \t");
    for (const std::string key : {"ROOT", "JOINT"}) {
      if (word == std::string::npos || line.compare(word, key.size(), key) != 0) continue;
      const std::size_t name = line.find_first_not_of(" \t", word + key.size());
      if (name == word + key.size() || name == std::string::npos || line[name] == '\r' || line[name] == '\n') break;
      const std::size_t name_end = std::min(line.find_first_of(" \t\r\n", name), line.size());
      const std::string fresh = "j" + std::to_string(k++);
      (*names)[line.substr(name, name_end - name)] = fresh;
      line = line.substr(0, name) + fresh + line.substr(name_end);
      break;
    }
    out += line;
  }
  return out;
}

// The roles come from geometry: renaming every joint moves no role to another node.
void expect_roles_not_by_name(Db& db, const std::string& bvh, const std::string& what) {
  std::map<std::string, std::string> names;
  const std::string other = renamed(bvh, &names);
  const auto a = roles_of(db, bvh);
  const auto b = roles_of(db, other);
  ASSERT_EQ(a.size(), b.size()) << what;
  for (const auto& [role, node] : a) {
    if (role == "height") {
      EXPECT_EQ(node, b.at(role)) << what;
      continue;
    }
    std::string expected = node;
    for (const auto& [from, to] : names) {
      if (node == from) expected = to;
      if (node == from + "_end") expected = to + "_end";
    }
    EXPECT_EQ(b.at(role), expected) << what << ": " << role;
  }
}

TEST(PoseRoles, SyntheticSkeletonsMatchedByGeometry) {
  Db db(temp_db("roles_synth"));
  using motion::SynthAction;
  using motion::SynthStyle;
  for (SynthStyle style : {SynthStyle::kCmu, SynthStyle::kBandai}) {
    for (SynthAction action : {SynthAction::kWalk, SynthAction::kDance, SynthAction::kKick}) {
      const std::string bvh = motion::format_bvh(motion::synth_clip(style, action, 60));
      const std::string what = std::string(style == SynthStyle::kCmu ? "cmu" : "bandai") + " action " +
                               std::to_string(static_cast<int>(action));
      expect_named_roles(roles_of(db, bvh), what);
      expect_roles_not_by_name(db, bvh, what);
    }
  }
}

TEST(PoseRoles, CorpusSkeletonsMatchedByGeometry) {
  const fs::path corpus = MOTION_CORPUS_DIR;
  if (!fs::exists(corpus)) GTEST_SKIP() << "no corpus at " << corpus;
  Db db(temp_db("roles_corpus"));
  std::vector<fs::path> files = {corpus / "cmu" / "01_01.bvh"};
  int bandai = 0;
  for (const auto& e : fs::directory_iterator(corpus / "bandai1")) {
    if (e.path().extension() == ".bvh" && bandai++ < 4) files.push_back(e.path());
  }
  std::sort(files.begin() + 1, files.end());
  for (const fs::path& f : files) {
    if (!fs::exists(f)) continue;
    const std::string bvh = read_text(f);
    expect_named_roles(roles_of(db, bvh), f.filename().string());
    expect_roles_not_by_name(db, bvh, f.filename().string());
  }
}

TEST(PoseRoles, NotAHumanoidSaysWhy) {
  Db db(temp_db("roles_none"));
  const std::string chain =
      "HIERARCHY\nROOT a\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
      "Yrotation\n  JOINT b\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    End Site\n    "
      "{\n"
      "      OFFSET 0 10 0\n    }\n  }\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n0 0 0 0 0 0 0 0 0\n0 0 0 0 0 0 0 0 0\n";
  std::string error;
  query(db, "SELECT motion_effectors(motion_encode(?1))", {chain}, &error);
  EXPECT_NE(error.find("pose features need a head, two hands and two feet"), std::string::npos) << error;
  // Such a clip is stored (without features) and is no answer of motion_nearest.
  ASSERT_EQ(db.exec("CREATE VIRTUAL TABLE lib USING motion_library(name TEXT)"), "");
  db.rows("INSERT INTO lib(name, motion) VALUES('stick', ?1)", {chain});
  db.rows("INSERT INTO lib(name, motion) VALUES('walk', ?1)",
          {motion::format_bvh(motion::synth_clip(motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 20))});
  EXPECT_EQ(db.one("SELECT count(*) FROM lib_pose WHERE data IS NULL"), "1");
  EXPECT_EQ(db.one("SELECT group_concat(DISTINCT name) FROM motion_nearest('lib', 'walk', 3, 100)"), "walk");
  query(db, "SELECT * FROM motion_nearest('lib', 'stick', 0)", {}, &error);
  EXPECT_NE(error.find("clip: 'stick' has no pose features"), std::string::npos) << error;
  EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('integrity-check')"), "");
}

// A library of the builtin synthetic clips (both skeletons), one of them twice (ties),
// and, when the corpus is here, clips of it.
void fill_library(Db& db, bool corpus) {
  ASSERT_EQ(
      db.exec("CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, options='" + std::string(kLossless) + "')"),
      "");
  for (const motion::SynthClip& c : motion::builtin_clips()) {
    const std::string bvh = motion::format_bvh(c.clip);
    db.rows("INSERT INTO lib(name, motion) VALUES(?1, ?2)", {c.name, bvh});
    if (c.name == "walk_bandai") db.rows("INSERT INTO lib(name, motion) VALUES('walk_bandai_copy', ?1)", {bvh});
  }
  const fs::path dir = MOTION_CORPUS_DIR;
  if (!corpus || !fs::exists(dir)) return;
  std::vector<fs::path> files = {dir / "cmu" / "01_01.bvh"};
  for (const auto& e : fs::directory_iterator(dir / "bandai1")) {
    if (e.path().extension() == ".bvh") files.push_back(e.path());
  }
  std::sort(files.begin() + 1, files.end());
  files.resize(std::min<std::size_t>(files.size(), 4));
  for (const fs::path& f : files) {
    db.rows("INSERT INTO lib(name, motion) VALUES(?1, ?2)", {f.stem().string(), read_text(f)});
  }
}

// The stored features of every clip, expanded, by name (the brute force reads <t>_pose itself).
struct Stored {
  std::string name;
  std::vector<std::int16_t> lanes;
  int frames = 0;
};
std::vector<Stored> stored(Db& db) {
  std::vector<Stored> out;
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db.get(),
                               "SELECT c.name, p.frame_time, p.data FROM lib_pose p JOIN lib_clip c ON c.id = p.clip "
                               "WHERE p.data IS NOT NULL ORDER BY c.name",
                               -1, &s, nullptr),
            SQLITE_OK);
  while (sqlite3_step(s) == SQLITE_ROW) {
    Stored c;
    c.name = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(s, 2));
    auto f = pose::unpack_features(data, static_cast<std::size_t>(sqlite3_column_bytes(s, 2)),
                                   sqlite3_column_double(s, 1));  // the exact double: the velocities depend on it
    EXPECT_TRUE(f.ok()) << c.name;
    if (!f.ok()) continue;
    c.frames = f->frames;
    c.lanes.resize(static_cast<std::size_t>(f->frames) * pose::kLanes);
    pose::expand_features(f->q.data(), f->frames, f->frame_time, c.lanes.data());
    out.push_back(std::move(c));
  }
  sqlite3_finalize(s);
  return out;
}

// A distance as SQLite's printf('%.17g') writes it (not quite C's).
std::string sql_text(Db& db, std::int64_t squared) {
  static std::map<std::int64_t, std::string> done;
  auto it = done.find(squared);
  if (it != done.end()) return it->second;
  char d[64];
  std::snprintf(d, sizeof d, "%.17g", pose::reported_distance(static_cast<std::int32_t>(squared)));
  return done[squared] = db.one(std::string("SELECT printf('%.17g', ") + d + ")");
}

// motion_nearest by brute force: every distance, sorted by (distance, name, frame), the first k.
Rows brute(Db& db, const std::vector<Stored>& all, const std::string& clip, int frame, int k,
           const std::string& exclude) {
  const Stored* q = nullptr;
  for (const Stored& s : all) {
    if (s.name == clip) q = &s;
  }
  EXPECT_NE(q, nullptr) << clip;
  if (!q) return {};
  const std::int16_t* query_lanes = q->lanes.data() + static_cast<std::size_t>(frame) * pose::kLanes;
  struct Cand {
    std::int64_t d;
    std::string name;
    int frame;
  };
  std::vector<Cand> cands;
  for (const Stored& s : all) {
    for (int f = 0; f < s.frames; ++f) {
      if (s.name == clip && exclude == "'clip'") continue;
      if (s.name == clip && !exclude.empty() && exclude != "'clip'" && std::abs(f - frame) <= std::stoi(exclude)) {
        continue;
      }
      std::int64_t d = 0;
      for (int i = 0; i < pose::kLanes; ++i) {
        const std::int64_t x = query_lanes[i] - s.lanes[static_cast<std::size_t>(f) * pose::kLanes + i];
        d += x * x;
      }
      cands.push_back({d, s.name, f});
    }
  }
  std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) {
    if (a.d != b.d) return a.d < b.d;
    if (a.name != b.name) return a.name < b.name;
    return a.frame < b.frame;
  });
  Rows out;
  for (std::size_t i = 0; i < cands.size() && i < static_cast<std::size_t>(k); ++i) {
    out.push_back({cands[i].name, std::to_string(cands[i].frame), sql_text(db, cands[i].d)});
  }
  return out;
}

Rows nearest(Db& db, const std::string& clip, int frame, int k, const std::string& exclude) {
  return query(db,
               "SELECT name, frame, printf('%.17g', distance) FROM motion_nearest('lib', ?1, " + std::to_string(frame) +
                   ", " + std::to_string(k) + (exclude.empty() ? "" : ", " + exclude) + ")",
               {clip});
}

// "" when equal, else the first row that differs.
std::string first_difference(const Rows& a, const Rows& b) {
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    auto row = [](const Rows& r, std::size_t at) {
      return at < r.size() ? r[at][0] + " " + r[at][1] + " " + r[at][2] : std::string("(none)");
    };
    if (i >= a.size() || i >= b.size() || a[i] != b[i]) {
      return "row " + std::to_string(i) + ": " + row(a, i) + " against " + row(b, i);
    }
  }
  return "";
}

void expect_same_as_brute_force(Db& db, const std::vector<std::string>& clips) {
  const std::vector<Stored> all = stored(db);
  for (const std::string& clip : clips) {
    const int frames = std::stoi(db.one("SELECT frames FROM lib WHERE name = ?1", {clip}));
    for (int frame : {0, frames / 2, frames - 1}) {
      for (int k : {1, 10, 1000}) {
        for (const std::string& ex : {std::string(), std::string("'clip'"), std::string("0"), std::string("7")}) {
          EXPECT_EQ(first_difference(nearest(db, clip, frame, k, ex), brute(db, all, clip, frame, k, ex)), "")
              << clip << " frame " << frame << " k " << k << " exclude " << ex;
        }
      }
    }
  }
}

TEST(Nearest, SameAsBruteForceOverStoredFeatures) {
  Db db(temp_db("nearest_same"));
  fill_library(db, false);
  expect_same_as_brute_force(db, {"walk_cmu", "kick_bandai", "walk_bandai"});
  // The copy ties with its original frame for frame (and the walk cycle repeats): the
  // poses at distance 0 come by name, then frame, the copy's after the original's.
  Rows zero;
  for (const auto& row : nearest(db, "walk_bandai", 10, 50, "")) {
    if (row[2] == "0") zero.push_back(row);
  }
  Rows sorted = zero;
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
    return a[0] != b[0] ? a[0] < b[0] : std::stoi(a[1]) < std::stoi(b[1]);
  });
  EXPECT_EQ(zero, sorted);
  ASSERT_GE(zero.size(), 2u);
  EXPECT_EQ(zero.front(), (std::vector<std::string>{"walk_bandai", "10", "0"}));
  EXPECT_NE(std::find(zero.begin(), zero.end(), std::vector<std::string>{"walk_bandai_copy", "10", "0"}), zero.end());
  EXPECT_EQ(zero.size() % 2, 0u);  // each pose of the original once more in the copy
}

TEST(Nearest, CorpusSameAsBruteForce) {
  if (!fs::exists(MOTION_CORPUS_DIR)) GTEST_SKIP() << "no corpus";
  Db db(temp_db("nearest_corpus"));
  fill_library(db, true);
  ASSERT_GT(std::stoi(db.one("SELECT count(*) FROM lib")), 6);
  expect_same_as_brute_force(db, {"01_01", db.one("SELECT name FROM lib WHERE name LIKE 'dataset%' LIMIT 1")});
  // Clips of another skeleton are answers too: the feature is in skeleton heights.
  EXPECT_EQ(db.one("SELECT count(DISTINCT name) > 1 FROM motion_nearest('lib', '01_01', 100, 1000, 'clip')"), "1");
}

TEST(Nearest, StreamFromOutsideAsTheNamedClip) {
  Db db(temp_db("nearest_blob"));
  fill_library(db, false);
  const motion_test::Bytes m = db.blob("SELECT motion FROM lib WHERE name = 'kick_bandai'");
  const Rows by_blob = query(db, "SELECT name, frame, distance FROM motion_nearest('lib', ?1, 30, 12)", {m});
  const Rows by_name = query(db, "SELECT name, frame, distance FROM motion_nearest('lib', 'kick_bandai', 30, 12)");
  EXPECT_EQ(by_blob, by_name);
  // The WHERE form of the hidden columns, and ORDER BY distance without a sort.
  EXPECT_EQ(query(db,
                  "SELECT name, frame, distance FROM motion_nearest WHERE library = 'lib' AND clip = 'kick_bandai' AND "
                  "query_frame = 30 AND k = 12 ORDER BY distance"),
            by_name);
}

TEST(Nearest, WritesRollbackAndCommandsKeepTheFeaturesInStep) {
  Db db(temp_db("nearest_writes"));
  fill_library(db, false);
  auto check = [&](const std::string& what) {
    EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('integrity-check')"), "") << what;
    EXPECT_EQ(db.one("SELECT count(*) FROM lib_pose"), db.one("SELECT count(*) FROM lib")) << what;
    const std::vector<Stored> all = stored(db);
    EXPECT_EQ(nearest(db, "walk_cmu", 20, 15, ""), brute(db, all, "walk_cmu", 20, 15, "")) << what;
  };
  check("filled");
  const std::string dance =
      motion::format_bvh(motion::synth_clip(motion::SynthStyle::kCmu, motion::SynthAction::kDance, 40));
  db.rows("UPDATE lib SET motion = ?1 WHERE name = 'kick_bandai'", {dance});
  check("motion updated");
  EXPECT_EQ(db.exec("UPDATE lib SET rowid = 77 WHERE name = 'dance_bandai'"), "");
  check("rowid moved");
  EXPECT_EQ(db.exec("DELETE FROM lib WHERE name = 'walk_bandai'"), "");
  check("deleted");
  // Inside a transaction the cache sees the transaction's writes; after ROLLBACK the rows before it.
  const Rows before = nearest(db, "walk_cmu", 20, 15, "");
  EXPECT_EQ(db.exec("BEGIN"), "");
  db.rows("INSERT INTO lib(name, motion) VALUES('dance2', ?1)", {dance});
  const Rows inside = nearest(db, "walk_cmu", 20, 15, "");
  EXPECT_EQ(inside, brute(db, stored(db), "walk_cmu", 20, 15, ""));
  EXPECT_EQ(db.exec("ROLLBACK"), "");
  EXPECT_EQ(nearest(db, "walk_cmu", 20, 15, ""), before);
  check("rolled back");
  // Another connection's write is seen (data_version): a copy of kick_bandai's stream.
  EXPECT_NE(nearest(db, "kick_bandai", 10, 1, "'clip'").at(0).at(0), "dance3");
  {
    Db other(sqlite3_db_filename(db.get(), "main"));
    other.rows("INSERT INTO lib(name, motion) VALUES('dance3', ?1)", {dance});
  }
  check("written by another connection");
  const Rows copy = nearest(db, "kick_bandai", 10, 1, "'clip'");
  ASSERT_EQ(copy.size(), 1u);
  EXPECT_EQ(copy[0], (std::vector<std::string>{"dance3", "10", "0"}));
}

TEST(Nearest, TableWithoutFeaturesAnswersByBruteForceUntilRebuilt) {
  Db db(temp_db("nearest_old"));
  fill_library(db, false);
  const Rows with = nearest(db, "dance_bandai", 12, 20, "3");
  EXPECT_EQ(db.exec("DROP TABLE lib_pose"), "");
  EXPECT_EQ(nearest(db, "dance_bandai", 12, 20, "3"), with);
  EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('integrity-check')"), "");
  EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('rebuild')"), "");
  EXPECT_EQ(db.one("SELECT count(*) FROM lib_pose"), "5");
  EXPECT_EQ(nearest(db, "dance_bandai", 12, 20, "3"), with);
  EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('integrity-check')"), "");
}

// The library written before the digest and the indexes: answered from its streams, then the same from
// <t>_pose once rebuilt (its pose rows bound through the header rows: it has no digest column).
TEST(Nearest, GoldenLibraryAnswersBeforeAndAfterRebuild) {
  const fs::path golden = fs::path(MOTION_SOURCE_DIR) / "tests" / "data" / "golden_library" / "library_v1.db";
  const std::string copy = temp_db("nearest_golden");
  fs::copy_file(golden, copy, fs::copy_options::overwrite_existing);
  Db db(copy);
  EXPECT_EQ(db.one("SELECT count(*) FROM sqlite_schema WHERE name = 'lib_pose'"), "0");
  const std::string clip = db.one("SELECT name FROM lib ORDER BY rowid LIMIT 1");
  const Rows before = nearest(db, clip, 2, 25, "");
  ASSERT_FALSE(before.empty());
  ASSERT_EQ(db.exec("INSERT INTO lib(lib) VALUES('rebuild')"), "");
  EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('integrity-check')"), "");
  EXPECT_EQ(nearest(db, clip, 2, 25, ""), before);
  EXPECT_EQ(first_difference(before, brute(db, stored(db), clip, 2, 25, "")), "");
}

// A library whose <t>_pose holds BLOBs of version 1 (1/1024 of the height; made by
// `motion import pose_v1.db walk_cmu.bvh kick_bandai.bvh dance_bandai.bvh --table lib`
// of `motion demo`'s clips, commit 4ea8870): read as they are, checked, and
// rebuilt into version 2 by 'rebuild', answering the same as brute force before and after.
TEST(Nearest, PoseVersion1LibraryAnswersAndIsRebuilt) {
  const fs::path golden = fs::path(MOTION_SOURCE_DIR) / "tests" / "data" / "golden_library" / "pose_v1.db";
  const std::string copy = temp_db("nearest_pose_v1");
  fs::copy_file(golden, copy, fs::copy_options::overwrite_existing);
  Db db(copy);
  EXPECT_EQ(db.one("SELECT group_concat(DISTINCT hex(substr(data, 1, 1))) FROM lib_pose"), "01");
  EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('integrity-check')"), "");
  for (const std::string clip : {"walk_cmu", "kick_bandai"}) {
    EXPECT_EQ(first_difference(nearest(db, clip, 20, 30, ""), brute(db, stored(db), clip, 20, 30, "")), "") << clip;
  }
  const std::vector<Stored> old = stored(db);
  // A changed byte, its digest made to fit: integrity-check still finds that the features are not the stream's.
  {
    EXPECT_EQ(db.exec("SAVEPOINT s"), "");
    sqlite3_stmt* st = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db.get(), "SELECT data FROM lib_pose WHERE clip = 1", -1, &st, nullptr), SQLITE_OK);
    ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
    const auto* b = static_cast<const std::uint8_t*>(sqlite3_column_blob(st, 0));
    std::vector<std::uint8_t> data(b, b + sqlite3_column_bytes(st, 0));
    sqlite3_finalize(st);
    data[40] ^= 0x55;
    ASSERT_EQ(
        sqlite3_prepare_v2(db.get(), "UPDATE lib_pose SET data = ?1, digest = ?2 WHERE clip = 1", -1, &st, nullptr),
        SQLITE_OK);
    sqlite3_bind_blob(st, 1, data.data(), static_cast<int>(data.size()), SQLITE_STATIC);
    sqlite3_bind_int64(st, 2, motion::library::content_hash_sql(data.data(), data.size()));
    EXPECT_EQ(sqlite3_step(st), SQLITE_DONE);
    sqlite3_finalize(st);
    EXPECT_NE(
        db.exec("INSERT INTO lib(lib) VALUES('integrity-check')").find("its pose features differ from the stream"),
        std::string::npos);
    EXPECT_EQ(db.exec("ROLLBACK TO s; RELEASE s"), "");
  }
  ASSERT_EQ(db.exec("INSERT INTO lib(lib) VALUES('rebuild')"), "");
  EXPECT_EQ(db.one("SELECT group_concat(DISTINCT hex(substr(data, 1, 1))) FROM lib_pose"), "02");
  EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('integrity-check')"), "");
  for (const std::string clip : {"walk_cmu", "kick_bandai"}) {
    EXPECT_EQ(first_difference(nearest(db, clip, 20, 30, ""), brute(db, stored(db), clip, 20, 30, "")), "") << clip;
  }
  // Each position of version 2 is that of version 1 to the rounding of 1/256 of the height.
  const std::vector<Stored> now = stored(db);
  ASSERT_EQ(now.size(), old.size());
  for (std::size_t c = 0; c < now.size(); ++c) {
    ASSERT_EQ(now[c].lanes.size(), old[c].lanes.size());
    for (std::size_t i = 0; i < now[c].lanes.size(); ++i) {
      if (i % pose::kLanes >= static_cast<std::size_t>(pose::kPositionValues)) continue;
      ASSERT_LE(std::abs(now[c].lanes[i] - old[c].lanes[i]), pose::kStoredStep / 2) << now[c].name << " " << i;
      ASSERT_EQ(now[c].lanes[i] % pose::kStoredStep, 0);
    }
  }
}

TEST(Nearest, BadArgumentsNameTheArgument) {
  Db db(temp_db("nearest_bad"));
  fill_library(db, false);
  const struct {
    const char* call;
    const char* message;
  } cases[] = {
      {"motion_nearest(1, 'walk_cmu', 0)", "motion_nearest: library must be the name of a motion_library table"},
      {"motion_nearest('nolib', 'walk_cmu', 0)", "motion_nearest: library: no motion_library table named 'nolib'"},
      {"motion_nearest('lib', 'nope', 0)", "motion_nearest: clip: no clip named 'nope' in lib"},
      {"motion_nearest('lib', 3, 0)", "motion_nearest: clip must be a clip's name (TEXT) or a motion stream (BLOB)"},
      {"motion_nearest('lib', x'00', 0)", "motion_nearest: clip"},
      {"motion_nearest('lib', 'walk_cmu', 480)",
       "motion_nearest: frame 480 is out of range: clip 'walk_cmu' has frames 0..479"},
      {"motion_nearest('lib', 'walk_cmu', -1)", "motion_nearest: frame -1 is out of range"},
      {"motion_nearest('lib', 'walk_cmu', 'a')", "motion_nearest: frame"},
      {"motion_nearest('lib', 'walk_cmu', 0, 0)", "motion_nearest: k must be 1..1000, not 0"},
      {"motion_nearest('lib', 'walk_cmu', 0, 1001)", "motion_nearest: k must be 1..1000, not 1001"},
      {"motion_nearest('lib', 'walk_cmu', 0, 5, 'own')", "motion_nearest: exclude must be 'clip'"},
      {"motion_nearest('lib', 'walk_cmu', 0, 5, -2)", "motion_nearest: exclude must be 'clip'"},
      {"motion_nearest('lib', 'walk_cmu')", "motion_nearest: missing argument frame"},
  };
  for (const auto& c : cases) {
    std::string error;
    query(db, std::string("SELECT * FROM ") + c.call, {}, &error);
    EXPECT_NE(error.find(c.message), std::string::npos) << c.call << ": " << error;
  }
}

TEST(Nearest, DamagedRowsAreReported) {
  Db db(temp_db("nearest_damaged"));
  fill_library(db, false);
  auto errors = [&](const std::string& damage, const std::string& query_error, const std::string& check_error) {
    EXPECT_EQ(db.exec("SAVEPOINT s"), "");
    EXPECT_EQ(db.exec(damage), "") << damage;
    std::string error;
    query(db, "SELECT * FROM motion_nearest('lib', 'walk_cmu', 3)", {}, &error);
    EXPECT_NE(error.find(query_error), std::string::npos) << damage << ": " << error;
    const std::string checked = db.exec("INSERT INTO lib(lib) VALUES('integrity-check')");
    EXPECT_NE(checked.find(check_error), std::string::npos) << damage << ": " << checked;
    EXPECT_EQ(db.exec("ROLLBACK TO s; RELEASE s"), "");
  };
  const std::string name = "(SELECT id FROM lib_clip WHERE name = 'kick_bandai')";
  // A feature byte changed: its digest no longer fits.
  errors("UPDATE lib_pose SET data = substr(data, 1, 40) || x'55' || substr(data, 42) WHERE clip = " + name,
         "pose features are damaged", "its pose features differ from the stream");
  // Rows swapped between two clips, a row missing, a row more.
  errors("UPDATE lib_pose SET clip = -clip WHERE clip IN (1, 2); UPDATE lib_pose SET clip = 3 - (-clip) WHERE clip < 0",
         "its pose row does not describe its stream", "its pose row does not describe its stream");
  errors("DELETE FROM lib_pose WHERE clip = " + name, "its pose row is missing", "its pose row is missing");
  errors("INSERT INTO lib_pose SELECT 999, frames, frame_time, header, digest, data FROM lib_pose LIMIT 1",
         "pose rows for 6 clips, the table holds 5", "the pose features have rows for 6 clips");
  // Undamaged again.
  EXPECT_EQ(db.exec("INSERT INTO lib(lib) VALUES('integrity-check')"), "");
}

}  // namespace
