// Every read column of the motion_library table (docs/library.md, "Columns")
// against the scalar and table-valued functions (docs/sql.md) on the same
// stream, for every codec and mode: `motion`, `clip`, `bvh` and `trajectory`,
// whole, over frame ranges and at levels. The table reads only the rows a
// part needs (needed_chunks, trajectory_reads); the functions get the whole
// stream, so any chunk a read forgets shows here.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "library_test_db.h"
#include "motion/bvh.h"
#include "motion/bvh_precision.h"
#include "motion/codec.h"
#include "motion/synth.h"
#include "test_support.h"

namespace {

using motion_test::Bytes;
using motion_test::bytes_of;
using motion_test::Db;
using motion_test::one;
using motion_test::Param;
using motion_test::select;

// The frames [from, to] of a read; nullopt: the parameter is not given.
struct Part {
  int level = 0;
  std::optional<int> from;
  std::optional<int> to;
};

std::string describe(const Part& p) {
  return "level " + std::to_string(p.level) + " frames " + (p.from ? std::to_string(*p.from) : "-") + ".." +
         (p.to ? std::to_string(*p.to) : "-");
}

// The library's FROM and WHERE for a clip of `table` and a part.
std::string where(const std::string& table, const std::string& name, const Part& p) {
  std::string w = " FROM " + table + " WHERE name = '" + name + "'";
  if (p.level != 0) w += " AND level = " + std::to_string(p.level);
  if (p.from) w += " AND from_frame = " + std::to_string(*p.from);
  if (p.to) w += " AND to_frame = " + std::to_string(*p.to);
  return w;
}

// What the functions give for a part of stream `m`: the clip of frames
// k x 2^level of [from, to] (decode_stream_level's), as BVH text.
// Progressive streams: their level-L preview holds exactly those frames;
// the others: every 2^level-th frame of the decoded range.
std::string expected_bvh(sqlite3* db, const Bytes& m, const motion::StreamInfo& info, const Part& p,
                         const std::string& what) {
  const int from = p.from.value_or(0);
  const int to = p.to.value_or(info.frames - 1);
  const int stride = 1 << p.level;
  if (p.level == 0) return one(db, "SELECT motion_decode(?1, ?2, ?3)", {m, from, to}, what);
  const bool progressive = info.levels > 0;
  if (progressive) {
    return one(db, "SELECT motion_decode(motion_preview(?1, ?2), ?3, ?4)",
               {m, p.level, (from + stride - 1) / stride, to / stride}, what);
  }
  motion::StatusOr<motion::Clip> range =
      motion::parse_bvh(one(db, "SELECT motion_decode(?1, ?2, ?3)", {m, from, to}, what), what);
  EXPECT_TRUE(range.ok()) << what;
  if (!range.ok()) return "";
  motion::Clip sub = *range;
  sub.values.clear();
  sub.frames = 0;
  sub.frame_time = range->frame_time * stride;
  const auto channels = static_cast<std::size_t>(range->channel_count());
  for (int f = (from + stride - 1) / stride * stride; f <= to; f += stride) {
    const auto row = range->values.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(f - from) * channels);
    sub.values.insert(sub.values.end(), row, row + static_cast<std::ptrdiff_t>(channels));
    ++sub.frames;
  }
  // Printed as the bvh column prints a stream's values (to its precision; motion/bvh_precision.h).
  return motion::format_bvh(sub, motion::stream_precision(info, sub));
}

// The options that encode a part again as the library's `clip` does (docs/library.md): the
// stream's codec, segment length, wavelet levels and IK damping, lossless, at its step, or
// (a max-error stream) at its bound and shell.
std::string reencode_json(const motion::StreamInfo& info) {
  nlohmann::json o;
  o["codec"] = motion::codec_name(info.codec);
  o["segment"] = info.segment_frames;
  if (info.codec == motion::CodecId::kIkbp) o["lambda"] = info.lambda;
  if (info.mode == motion::CodingMode::kLossless) {
    o["lossless"] = true;
    return o.dump();
  }
  if (info.mode == motion::CodingMode::kMaxError) {
    o["max_error"] = info.max_error;
    o["shell"] = info.shell;
  } else {
    o["step"] = info.step;
  }
  if (info.levels > 0) o["levels"] = info.levels;
  return o.dump();
}

// Points [[x,y,z],...] of a trajectory's JSON.
std::vector<double> points_of(const std::string& json, const std::string& what) {
  std::vector<double> out;
  nlohmann::json j = nlohmann::json::parse(json, nullptr, false);
  EXPECT_TRUE(j.is_array()) << what << ": " << json.substr(0, 200);
  if (!j.is_array()) return out;
  for (const nlohmann::json& p : j) {
    for (const nlohmann::json& v : p) out.push_back(v.get<double>());
  }
  return out;
}

// x, y, z of motion_trajectory as exact doubles (the text of a REAL loses digits).
std::vector<double> function_points(sqlite3* db, const Bytes& m, const Param& joint, int from, int to,
                                    const std::string& what) {
  std::vector<double> out;
  sqlite3_stmt* s = nullptr;
  const char* sql = "SELECT x, y, z FROM motion_trajectory(?1, ?2) WHERE frame BETWEEN ?3 AND ?4 ORDER BY frame";
  EXPECT_EQ(sqlite3_prepare_v2(db, sql, -1, &s, nullptr), SQLITE_OK) << what;
  sqlite3_bind_blob(s, 1, m.data(), static_cast<int>(m.size()), SQLITE_TRANSIENT);
  if (const auto* n = std::get_if<std::int64_t>(&joint)) sqlite3_bind_int64(s, 2, *n);
  if (const auto* t = std::get_if<std::string>(&joint)) sqlite3_bind_text(s, 2, t->c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(s, 3, from);
  sqlite3_bind_int(s, 4, to);
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    for (int i = 0; i < 3; ++i) out.push_back(sqlite3_column_double(s, i));
  }
  EXPECT_EQ(rc, SQLITE_DONE) << what << ": " << sqlite3_errmsg(db);
  sqlite3_finalize(s);
  return out;
}

// Checks every read column of clip `name` of library `table` in `db`, whose
// stream is `m`, at each part that applies to it.
void check_every_column(sqlite3* db, const std::string& table, const std::string& name, const Bytes& m,
                        const std::string& label) {
  motion::StatusOr<motion::StreamInfo> info = motion::read_stream_info(m.data(), m.size());
  ASSERT_TRUE(info.ok()) << label << ": " << info.status().message();
  const int last = info->frames - 1;
  const int top = motion::max_preview_level(*info);
  const std::vector<Part> parts = {
      {0, {}, {}},           {1, {}, {}}, {2, {}, {}},     {top, {}, {}},        {0, 5, last * 3 / 4},
      {0, last / 2 - 3, {}}, {0, {}, 9},  {0, last, last}, {1, 3, last * 3 / 4}, {2, 4, last - 3},
  };
  const std::vector<Param> joints = {std::string("Head"), std::string("Head_end"), std::int64_t{0},
                                     std::string("LeftToeBase_end"), std::string("Toes_L_end")};
  for (const Part& p : parts) {
    if (p.level > top) continue;
    const std::string what = label + ", " + describe(p);
    const std::string at = where(table, name, p);
    // bvh: decode_stream_level of the part.
    EXPECT_EQ(one(db, "SELECT bvh" + at, {}, what + ", bvh"), expected_bvh(db, m, *info, p, what)) << what << ", bvh";
    // clip: the stream itself, its preview, or the part encoded again with the stream's own parameters.
    const Bytes clip = bytes_of(one(db, "SELECT clip" + at, {}, what + ", clip"));
    Bytes expected;
    if (!p.from && !p.to) {
      expected = p.level == 0 ? m : bytes_of(one(db, "SELECT motion_preview(?1, ?2)", {m, p.level}, what));
    } else {
      // The part's exact values (the bvh column prints a lossy stream's to its precision).
      motion::StatusOr<motion::Clip> part =
          motion::decode_stream_level(m.data(), m.size(), p.level, p.from.value_or(0), p.to.value_or(info->frames - 1));
      ASSERT_TRUE(part.ok()) << what << ": " << part.status().message();
      expected = bytes_of(one(db, "SELECT motion_encode(?1, ?2)", {motion::format_bvh(*part), reencode_json(*info)},
                              what + ", re-encode"));
    }
    if (clip != expected) {
      std::size_t at_byte = 0;
      while (at_byte < clip.size() && at_byte < expected.size() && clip[at_byte] == expected[at_byte]) ++at_byte;
      ADD_FAILURE() << what << ", clip: " << clip.size() << " bytes, expected " << expected.size()
                    << ", first difference at byte " << at_byte << "\n  "
                    << one(db, "SELECT motion_info(?1)", {clip}, what) << "\n  "
                    << one(db, "SELECT motion_info(?1)", {expected}, what);
    }
    // trajectory: motion_trajectory over the frames (the level does not apply).
    for (const Param& joint : joints) {
      const std::string jname = std::holds_alternative<std::string>(joint) ? std::get<std::string>(joint) : "node 0";
      if (std::holds_alternative<std::string>(joint) && info->skeleton.find(jname) < 0) continue;
      const std::string jw = what + ", trajectory of " + jname;
      const std::vector<double> got = points_of(one(db, "SELECT trajectory" + at + " AND joint = ?1", {joint}, jw), jw);
      const std::vector<double> want = function_points(db, m, joint, p.from.value_or(0), p.to.value_or(last), jw);
      EXPECT_EQ(got.size(), want.size()) << jw;
      EXPECT_TRUE(got == want) << jw;
    }
  }
  EXPECT_TRUE(bytes_of(one(db, "SELECT motion FROM " + table + " WHERE name = ?1", {name}, label)) == m) << label;
}

// The streams of the matrix (options: the table's; the clip goes in as BVH text).
using Config = motion_test::SynthRecipe;
const Config kConfigs[] = {
    {"spblf_lossless", motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 40,
     R"({"codec":"spblf","lossless":true,"segment":16})"},
    {"spblf_step", motion::SynthStyle::kBandai, motion::SynthAction::kKick, 41,
     R"({"codec":"spblf","step":0.5,"segment":16})"},
    {"spblf_max_error", motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 40,
     R"({"codec":"spblf","max_error":0.05,"segment":12})"},
    {"ikbp_lossless", motion::SynthStyle::kBandai, motion::SynthAction::kKick, 40,
     R"({"codec":"ikbp","lossless":true,"segment":16})"},
    {"ikbp_step", motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 40,
     R"({"codec":"ikbp","step":0.5,"segment":16})"},
    {"ikbp_max_error", motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 48,
     R"({"codec":"ikbp","max_error":0.05,"segment":16})"},
    {"ikbp_max_error_bandai", motion::SynthStyle::kBandai, motion::SynthAction::kDance, 40,
     R"({"codec":"ikbp","max_error":0.5,"segment":10})"},
    {"ibkf_lossless", motion::SynthStyle::kBandai, motion::SynthAction::kDance, 40,
     R"({"codec":"ibkf","lossless":true,"segment":16})"},
    {"ibkf_step", motion::SynthStyle::kBandai, motion::SynthAction::kDance, 40,
     R"({"codec":"ibkf","step":0.5,"segment":16})"},
    {"ibkf_max_error", motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 40,
     R"({"codec":"ibkf","max_error":0.05,"segment":16})"},
    {"fkbc_lossless", motion::SynthStyle::kBandai, motion::SynthAction::kWalk, 40,
     R"({"codec":"fkbc","lossless":true,"segment":16})"},
    {"fkbc_step", motion::SynthStyle::kBandai, motion::SynthAction::kWalk, 48,
     R"({"codec":"fkbc","step":0.5,"segment":16})"},
    {"fkbc_step_2_levels", motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 44,
     R"({"codec":"fkbc","step":0.5,"levels":2,"segment":8})"},
    {"fkbc_max_error", motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 40,
     R"({"codec":"fkbc","max_error":0.05,"segment":16})"},
    {"dwt_lossless", motion::SynthStyle::kBandai, motion::SynthAction::kKick, 40,
     R"({"codec":"dwt","lossless":true,"segment":16})"},
    {"dwt_step", motion::SynthStyle::kBandai, motion::SynthAction::kKick, 48,
     R"({"codec":"dwt","step":0.5,"segment":16})"},
    {"dwt_step_2_levels", motion::SynthStyle::kBandai, motion::SynthAction::kKick, 45,
     R"({"codec":"dwt","step":0.5,"levels":2,"segment":8})"},
    {"dwt_step_1_level", motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 40,
     R"({"codec":"dwt","step":1,"levels":1,"segment":4})"},
    {"dwt_max_error", motion::SynthStyle::kBandai, motion::SynthAction::kDance, 40,
     R"({"codec":"dwt","max_error":0.05,"segment":16})"},
};

class LibraryMatrix : public testing::TestWithParam<Config> {};

TEST_P(LibraryMatrix, EveryColumnAndPartAgreesWithTheFunctions) {
  const Config& c = GetParam();
  Db db(":memory:");
  ASSERT_EQ(
      db.exec("CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, options='" + std::string(c.options) + "')"),
      "");
  // Another clip first: the clip read is not the table's first.
  std::string error;
  db.rows("INSERT INTO lib(name, motion) VALUES('other', ?1)",
          {motion::format_bvh(motion::synth_clip(c.style, motion::SynthAction::kDance, 20))}, nullptr, &error);
  ASSERT_EQ(error, "");
  const std::string bvh = c.bvh();
  db.rows("INSERT INTO lib(name, motion) VALUES('c', ?1)", {bvh}, nullptr, &error);
  ASSERT_EQ(error, "");
  const Bytes m = bytes_of(one(db.get(), "SELECT motion FROM lib WHERE name = 'c'", {}, c.name));
  // `motion` is what motion_encode gives for the same BVH and options.
  EXPECT_TRUE(m == bytes_of(one(db.get(), "SELECT motion_encode(?1, ?2)", {bvh, std::string(c.options)}, c.name)));
  check_every_column(db.get(), "lib", "c", m, c.name);
}

INSTANTIATE_TEST_SUITE_P(Codecs, LibraryMatrix, testing::ValuesIn(kConfigs),
                         [](const testing::TestParamInfo<Config>& i) { return std::string(i.param.name); });

// Every codec and mode is in the matrix with a stream of that mode (a
// max-error encode may keep the lossless stream, which would leave its mode out).
TEST(LibraryMatrixCoverage, EveryCodecAndModeHasAStream) {
  std::set<std::string> seen;
  for (const Config& c : kConfigs) {
    Db db(":memory:");
    const std::string bvh = c.bvh();
    seen.insert(one(db.get(),
                    "SELECT motion_codec(m) || ' ' || json_extract(motion_info(m), '$.mode') FROM "
                    "(SELECT motion_encode(?1, ?2) AS m)",
                    {bvh, std::string(c.options)}, c.name));
  }
  for (const char* codec : {"spblf", "ikbp", "ibkf", "fkbc", "dwt"}) {
    for (const char* mode : {"lossless", "step", "max_error"}) {
      EXPECT_TRUE(seen.count(std::string(codec) + " " + mode)) << codec << " " << mode;
    }
  }
}

// The corpus clip of issue 19 (finding 2): FKBC and DWT at their defaults, and lossy IKBP.
TEST(LibraryMatrixCorpus, RunClipAgreesWithTheFunctions) {
  MOTION_REQUIRE_CORPUS();
  std::ifstream in(motion_test::corpus_dir() + "/bandai1/dataset-1_run_normal_001.bvh", std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  ASSERT_FALSE(text.str().empty());
  for (const char* options : {R"({"codec":"fkbc"})", R"({"codec":"dwt","step":0.5})", R"({"codec":"ikbp"})"}) {
    Db db(":memory:");
    ASSERT_EQ(db.exec("CREATE VIRTUAL TABLE l USING motion_library(name, options='" + std::string(options) + "')"), "");
    std::string error;
    db.rows("INSERT INTO l(name, motion) VALUES('r', ?1)", {text.str()}, nullptr, &error);
    ASSERT_EQ(error, "") << options;
    // The issue's own query: as many points as motion_trajectory has rows.
    EXPECT_EQ(db.one("SELECT json_array_length(trajectory) FROM l WHERE joint = 'Head'"),
              db.one("SELECT count(*) FROM motion_trajectory((SELECT motion FROM l), 'Head')"))
        << options;
    const Bytes m = bytes_of(one(db.get(), "SELECT motion FROM l", {}, options));
    check_every_column(db.get(), "l", "r", m, std::string("corpus run, ") + options);
  }
}

}  // namespace
