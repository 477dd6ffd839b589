// The encode options (motion/encode_option_table.h) through all three of their
// readers: the command line (build/bin/motion), motion_encode's options JSON
// and the library table's options='{...}'. Every option of the table is
// accepted by each and gives the same stream; errors name the option in the
// reader's own vocabulary ("levels" in SQL, --levels on the command line).
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "motion/bvh.h"
#include "motion/codec.h"
#include "motion/encode_option_table.h"
#include "motion/encode_options_json.h"
#include "motion/json_writer.h"
#include "motion/synth.h"

namespace {

namespace fs = std::filesystem;
using motion::EncodeOption;
using motion::OptionKind;
using nlohmann::ordered_json;

const motion::Clip& test_clip() {
  static const motion::Clip clip = motion::synth_clip(motion::SynthStyle::kBandai, motion::SynthAction::kKick, 40);
  return clip;
}

// One folder per process (ctest runs this file's tests in parallel
// processes), removed when the process ends.
struct WorkDir {
  fs::path path = fs::temp_directory_path() / ("motion-options-test-" + std::to_string(getpid()));
  WorkDir() { fs::create_directories(path); }
  ~WorkDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

fs::path work_dir() {
  static const WorkDir dir;
  return dir.path;
}

std::string bvh_path() {
  const std::string path = (work_dir() / "clip.bvh").string();
  EXPECT_TRUE(motion::write_bvh_file(test_clip(), path).ok());
  return path;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CliRun {
  int status = -1;
  std::string err;
  std::string message;  // err's first line (a usage error's usage line follows it)
  std::string stream;   // the OUT.mot it wrote
};

// `motion encode clip.bvh out.mot ARGS...`
CliRun run_encode(const std::vector<std::string>& args) {
  const fs::path out = work_dir() / "out.mot";
  const fs::path err = work_dir() / "err.txt";
  fs::remove(out);
  std::string cmd = std::string(MOTION_CLI_PATH) + " encode '" + bvh_path() + "' '" + out.string() + "'";
  for (const std::string& a : args) cmd += " '" + a + "'";
  cmd += " > /dev/null 2> '" + err.string() + "'";
  CliRun r;
  const int rc = std::system(cmd.c_str());
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.err = read_all(err.string());
  r.message = r.err.substr(0, r.err.find('\n') + 1);
  if (fs::exists(out)) r.stream = read_all(out.string());
  return r;
}

// An in-memory database with the extension loaded; run() gives the first
// column of the first row as text (a BLOB as its bytes) or the error message.
class Sql {
 public:
  Sql() {
    sqlite3_open(":memory:", &db_);
    sqlite3_db_config(db_, SQLITE_DBCONFIG_ENABLE_LOAD_EXTENSION, 1, nullptr);
    char* err = nullptr;
    EXPECT_EQ(sqlite3_load_extension(db_, MOTION_EXTENSION_PATH, "sqlite3_motion_init", &err), SQLITE_OK);
    sqlite3_free(err);
  }
  ~Sql() { sqlite3_close_v2(db_); }

  // {ok, value or error}; ?1 is bound to `text`.
  std::pair<bool, std::string> run(const std::string& sql, const std::string& text = "") {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) return {false, sqlite3_errmsg(db_)};
    sqlite3_bind_text(s, 1, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
    std::string value;
    int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) {
      const auto* p = static_cast<const char*>(sqlite3_column_blob(s, 0));
      value.assign(p ? p : "", static_cast<std::size_t>(sqlite3_column_bytes(s, 0)));
      rc = sqlite3_step(s);
    }
    const bool ok = rc == SQLITE_DONE;
    if (!ok) value = sqlite3_errmsg(db_);
    sqlite3_finalize(s);
    return {ok, value};
  }

 private:
  sqlite3* db_ = nullptr;
};

std::string sql_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

// A value every option accepts alone with the fkbc codec, as flag text.
std::string example_text(const EncodeOption& o) {
  switch (o.kind) {
    case OptionKind::kCodec: return "fkbc";
    case OptionKind::kSwitch: return "";
    case OptionKind::kNumber: return "0.5";
    case OptionKind::kInteger: return o.max <= 16 ? std::to_string(std::min(3, static_cast<int>(o.max))) : "64";
    case OptionKind::kNames: return test_clip().skeleton.nodes[1].name;
    case OptionKind::kFrameRanges: return "0-3,10";
    case OptionKind::kIntegers: return "16,4,1";  // layer_steps of 3 layers (alone: 3 layers)
  }
  return "";
}

// The same options as the JSON object SQL takes.
std::string example_json(const EncodeOption& o) {
  motion::EncodeOptionSetter s;
  const std::optional<motion::OptionError> e =
      o.kind == OptionKind::kSwitch ? s.set(o, o.flag_sets) : s.set_text(o, example_text(o));
  EXPECT_FALSE(e.has_value()) << o.name << ": " << (e ? e->message : "");
  ordered_json j = ordered_json::parse(motion::encode_options_json(s.options()));
  j["codec"] = "fkbc";
  return motion::json_text(j);
}

std::vector<std::string> example_flags(const EncodeOption& o) {
  std::vector<std::string> args = {"--codec", "fkbc"};
  if (std::string_view(o.name) == "codec") return args;
  args.emplace_back(o.flag);
  if (o.kind != OptionKind::kSwitch) args.push_back(example_text(o));
  return args;
}

TEST(EncodeOptionTable, NamesAndFlagsAreUniqueAndFollowOneRule) {
  std::set<std::string> names, flags;
  for (const EncodeOption& o : motion::encode_option_table()) {
    EXPECT_TRUE(names.insert(o.name).second) << o.name;
    EXPECT_TRUE(flags.insert(o.flag).second) << o.flag;
    std::string flag = std::string(o.kind == OptionKind::kSwitch && !o.flag_sets ? "--no-" : "--") + o.name;
    for (char& c : flag) c = c == '_' ? '-' : c;
    EXPECT_EQ(flag, o.flag);
    EXPECT_EQ(motion::find_encode_option(o.name), &o);
    EXPECT_NE(std::string(o.help), "");
  }
  EXPECT_EQ(motion::find_encode_option("nope"), nullptr);
}

// Each option alone (with the fkbc codec, which takes them all): the command
// line, motion_encode and a library table accept it and write the same stream.
TEST(EncodeOptionTable, EveryOptionIsAcceptedBySqlTableAndCommandLine) {
  Sql sql;
  const std::string bvh = motion::format_bvh(test_clip());
  int table = 0;
  for (const EncodeOption& o : motion::encode_option_table()) {
    SCOPED_TRACE(o.name);
    const std::string json = example_json(o);
    const CliRun cli = run_encode(example_flags(o));
    ASSERT_EQ(cli.status, 0) << cli.err;
    const auto [ok, stream] = sql.run("SELECT motion_encode(?1, " + sql_quote(json) + ")", bvh);
    ASSERT_TRUE(ok) << json << ": " << stream;
    EXPECT_EQ(stream, cli.stream) << json;
    const std::string t = "lib" + std::to_string(table++);
    const auto created =
        sql.run("CREATE VIRTUAL TABLE " + t + " USING motion_library(name TEXT, options=" + sql_quote(json) + ")");
    ASSERT_TRUE(created.first) << created.second;
    ASSERT_TRUE(sql.run("INSERT INTO " + t + "(name, motion) VALUES('a', ?1)", bvh).first);
    EXPECT_EQ(sql.run("SELECT motion FROM " + t).second, cli.stream) << json;
  }
}

TEST(EncodeOptionTable, ErrorsNameTheOptionInEachReadersVocabulary) {
  Sql sql;
  const std::string bvh = motion::format_bvh(test_clip());
  const auto range = sql.run(R"(SELECT motion_encode(?1, '{"codec":"fkbc","levels":9}'))", bvh);
  EXPECT_EQ(range.second, "motion: options: \"levels\" must be an integer 0..8, not 9");
  const CliRun cli = run_encode({"--codec", "fkbc", "--levels", "9"});
  EXPECT_EQ(cli.status, 2);  // a usage error
  EXPECT_EQ(cli.message, "motion: --levels must be an integer 0..8, not 9\n");

  const auto codec = sql.run(R"(SELECT motion_encode(?1, '{"levels":3}'))", bvh);
  EXPECT_EQ(codec.second, "motion: options: \"levels\" applies to the fkbc and dwt codecs");
  EXPECT_EQ(run_encode({"--levels", "3"}).message, "motion: --levels applies to the fkbc and dwt codecs\n");

  const auto modes = sql.run(R"(SELECT motion_encode(?1, '{"step":1,"lossless":true}'))", bvh);
  EXPECT_EQ(modes.second, "motion: options: give at most one of \"lossless\", \"max_error\", \"step\"");
  EXPECT_EQ(run_encode({"--step", "1", "--lossless"}).message,
            "motion: give at most one of --lossless, --max-error, --step\n");

  // What depends on the clip: checked once it is parsed, in the same vocabulary.
  const auto joint = sql.run(R"(SELECT motion_encode(?1, '{"codec":"fkbc","roi_joints":["Nope"]}'))", bvh);
  EXPECT_EQ(joint.second, "motion: options: \"roi_joints\": no joint named 'Nope'");
  EXPECT_NE(run_encode({"--codec", "fkbc", "--roi-joints", "Nope"}).err.find(": --roi-joints: no joint named 'Nope'"),
            std::string::npos);

  // Frame ranges as each reader writes them: [0, 99] in JSON, 0-99 on the command line.
  const auto frames = sql.run(R"(SELECT motion_encode(?1, '{"codec":"fkbc","roi_frames":[[0,99]]}'))", bvh);
  EXPECT_EQ(frames.second, "motion: options: \"roi_frames\": [0, 99] is not within the clip's frames 0..39");
  EXPECT_NE(run_encode({"--codec", "fkbc", "--roi-frames", "0-99"})
                .err.find(": --roi-frames: 0-99 is not within the clip's frames 0..39"),
            std::string::npos);

  // A table refuses bad options when it is created.
  const auto table = sql.run(R"(CREATE VIRTUAL TABLE t USING motion_library(name TEXT, options='{"levels":-1}'))");
  EXPECT_NE(table.second.find("\"levels\" must be an integer 0..8, not -1"), std::string::npos) << table.second;

  // The codec API names fields as the JSON does.
  motion::EncodeOptions o;
  o.codec = motion::CodecId::kFkbc;
  o.levels = 9;
  EXPECT_EQ(motion::encode_clip(test_clip(), o).status().message(), "\"levels\" must be an integer 0..8");
}

TEST(EncodeOptionTable, UnknownKeysAndWrongTypesAreRefused) {
  Sql sql;
  const std::string bvh = motion::format_bvh(test_clip());
  const auto unknown = sql.run(R"(SELECT motion_encode(?1, '{"levelz":3}'))", bvh);
  EXPECT_EQ(unknown.second.rfind("motion: options: unknown key \"levelz\" (known: codec, lossless,", 0), 0u)
      << unknown.second;
  const auto table = sql.run(R"(CREATE VIRTUAL TABLE t USING motion_library(name TEXT, options='{"steps":1}'))");
  EXPECT_NE(table.second.find("unknown key \"steps\""), std::string::npos) << table.second;
  EXPECT_EQ(run_encode({"--levelz", "3"}).status, 2);
  for (const auto& [json, want] : std::vector<std::pair<std::string, std::string>>{
           {R"({"levels":"3"})", "\"levels\" must be an integer 0..8"},
           {R"({"levels":2.5})", "\"levels\" must be an integer 0..8, not 2.5"},
           {R"({"lossless":1})", "\"lossless\" must be true or false"},
           {R"({"fk_compensation":"no"})", "\"fk_compensation\" must be true or false"},
           {R"({"codec":"nope"})",
            "\"codec\" must be one of \"spblf\", \"ikbp\", \"fkbc\", \"ibkf\", \"dwt\", not 'nope'"},
           {R"({"roi_joints":"Head"})", "\"roi_joints\" must be an array of joint names"},
           {R"({"roi_frames":[[5,1]]})", "\"roi_frames\" must be an array of [from, to] frame pairs"},
           {R"({"step":1,"step":2})", "\"step\" is given twice"},
           {R"([1])", "expected a JSON object, not array"},
           {R"({"max_error":0.1,})", "offset 17: syntax error while parsing object key"},
       }) {
    const auto r = sql.run("SELECT motion_encode(?1, " + sql_quote(json) + ")", bvh);
    EXPECT_FALSE(r.first) << json;
    EXPECT_NE(r.second.find("motion: options: " + want), std::string::npos) << json << ": " << r.second;
  }
  EXPECT_EQ(run_encode({"--levels", "x"}).message, "motion: --levels must be an integer 0..8, not 'x'\n");
  EXPECT_EQ(run_encode({"--codec", "fkbc", "--roi-frames", "5-1"}).message,
            "motion: --roi-frames must be frame ranges A-B,C-D (0-based, inclusive, A <= B; C alone is C-C), "
            "not '5-1'\n");
}

// Messages are valid UTF-8 (Python's sqlite3 decodes them) and keep every
// character of what they quote: a multi-byte character is quoted whole, a byte
// that is no part of one as \xNN, a control character (NUL too) as \u00XX.
TEST(EncodeOptionTable, MessagesQuoteWholeCharactersAndEveryCharacter) {
  Sql sql;
  const std::string bvh = motion::format_bvh(test_clip());
  for (const auto& [json, want] : std::vector<std::pair<std::string, std::string>>{
           {"\xC3\xA9", "offset 0: syntax error while parsing value - invalid literal; last read: '\xC3\xA9'"},
           {"{\xE2\x82\xAC}",
            "offset 1: syntax error while parsing object key - invalid literal; last read: '{\xE2\x82\xAC'"},
           {"\xF0\x9F\x98\x80", "last read: '\xF0\x9F\x98\x80'"},
           {"\xC3", "last read: '\\xC3'"},
           {"{\xC3x", "last read: '{\\xC3'; expected string literal"},
           {"\xE2\x82", "last read: '\\xE2\\x82'"},
           {R"({"a\u0000b":1})", "unknown key \"a\\u0000b\" (known: codec,"},
           {R"({"codec":"a\u0000b"})", "not 'a\\u0000b'"},
           {R"({"codec":"fkbc","roi_joints":["a\u0001b"]})", "\"roi_joints\": no joint named 'a\\u0001b'"},
       }) {
    const auto r = sql.run("SELECT motion_encode(?1, CAST(" + sql_quote(json) + " AS TEXT))", bvh);
    EXPECT_FALSE(r.first) << json;
    EXPECT_NE(r.second.find(want), std::string::npos) << json << ": " << r.second;
  }
}

// What `motion import` writes as the table's options, parse_encode_options_json reads back.
TEST(EncodeOptionTable, OptionsJsonRoundTrips) {
  motion::EncodeOptionSetter s;
  for (const EncodeOption& o : motion::encode_option_table()) {
    if (o.coding_mode && std::string_view(o.name) != "step") continue;
    ASSERT_FALSE(o.kind == OptionKind::kSwitch ? s.set(o, o.flag_sets) : s.set_text(o, example_text(o)));
  }
  ASSERT_FALSE(s.finish());
  const std::string json = motion::encode_options_json(s.options());
  EXPECT_EQ(json,
            "{\"codec\":\"fkbc\",\"step\":0.5,\"segment\":64,\"shell\":0.5,\"lambda\":0.5,\"ikbp_revision\":2,"
            "\"ik_velocity\":0.5,\"ik_tip_velocity\":0.5,\"levels\":3,"
            "\"roi_joints\":[\"" +
                test_clip().skeleton.nodes[1].name +
                "\"],\"roi_frames\":[[0,3],[10,10]],\"fk_compensation\":false,\"favour_speed\":true,\"layers\":3,"
                "\"layer_steps\":[16,4,1]}");
  motion::StatusOr<motion::EncodeOptions> back = motion::parse_encode_options_json(json);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(motion::encode_options_json(*back), json);
  EXPECT_EQ(motion::encode_options_json(motion::EncodeOptions()), "{\"codec\":\"ikbp\"}");
}

// The documentation lists every option: a row of docs/sql.md's key table, a flag in docs/cli.md.
TEST(EncodeOptionTable, DocsListEveryOption) {
  const std::string sql = read_all(std::string(MOTION_SOURCE_DIR) + "/docs/sql.md");
  const std::string cli = read_all(std::string(MOTION_SOURCE_DIR) + "/docs/cli.md");
  for (const EncodeOption& o : motion::encode_option_table()) {
    EXPECT_NE(sql.find("| `" + std::string(o.name) + "` |"), std::string::npos) << o.name;
    EXPECT_NE(cli.find("`" + std::string(o.flag)), std::string::npos) << o.flag;
  }
}

// The reports' text format, which nlohmann's dump() would change.
TEST(ReportJson, KeepsTheReportsNumberAndStringFormat) {
  ordered_json v = {{"height", 170.0},     {"small", 1e-05}, {"third", 1.0 / 3},
                    {"nan", std::nan("")}, {"count", 7},     {"name", "a\"b\\\b\x01\xff"},
                    {"list", {1, 2.5}}};
  EXPECT_EQ(motion::json_text(v),
            "{\"height\":170,\"small\":1e-05,\"third\":0.3333333333333333,\"nan\":null,\"count\":7,"
            "\"name\":\"a\\\"b\\\\\\u0008\\u0001\xff\",\"list\":[1,2.5]}");
  motion::JsonWriter j;
  j.begin_object().key("a").begin_array().begin_array().value(1.5).end_array().value("x").end_array();
  j.key("b").begin_object().key("c").null().end_object().key("d").value(true).end_object();
  EXPECT_EQ(j.str(), "{\"a\":[[1.5],\"x\"],\"b\":{\"c\":null},\"d\":true}");
}

}  // namespace
