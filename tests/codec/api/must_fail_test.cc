// The inputs of tests/data/must_fail/ keep failing with the error code and
// message prefix that its MANIFEST.tsv lists (docs/reliability.md,
// "Corruption"): BVH files through motion::parse_bvh, streams through
// motion::read_stream_info and then motion::decode_stream. A failure prints
// the manifest line the file gives now.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "motion/bvh.h"
#include "motion/codec.h"
#include "motion/status.h"

namespace {

std::filesystem::path must_fail_dir() {
  return std::filesystem::path(MOTION_SOURCE_DIR) / "tests" / "data" / "must_fail";
}

struct Entry {
  std::string file;
  std::string code_name;
  int code = 0;
  std::string prefix;
};

// The manifest's entries: "file<TAB>code name<TAB>code number<TAB>message
// prefix" per line; blank lines and lines starting with '#' are comments.
std::vector<Entry> read_manifest() {
  std::vector<Entry> out;
  std::ifstream in(must_fail_dir() / "MANIFEST.tsv");
  EXPECT_TRUE(in.good()) << "cannot read " << (must_fail_dir() / "MANIFEST.tsv");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, '\t')) fields.push_back(field);
    if (fields.size() != 4) {
      ADD_FAILURE() << "MANIFEST.tsv:" << number << ": expected 4 tab-separated fields, found " << fields.size();
      continue;
    }
    Entry e{fields[0], fields[1], 0, fields[3]};
    try {
      e.code = std::stoi(fields[2]);
    } catch (const std::exception&) {
      ADD_FAILURE() << "MANIFEST.tsv:" << number << ": bad code number '" << fields[2] << "'";
      continue;
    }
    // The name and the number must agree with motion/status.h.
    EXPECT_STREQ(motion::error_code_name(static_cast<motion::ErrorCode>(e.code)), e.code_name.c_str())
        << "MANIFEST.tsv:" << number;
    EXPECT_FALSE(e.prefix.empty()) << "MANIFEST.tsv:" << number;
    out.push_back(e);
  }
  return out;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The first failure of the calls the file goes through (ok when none fails).
motion::Status first_failure(const std::string& name, const std::string& bytes) {
  if (ends_with(name, ".bvh")) return motion::parse_bvh(bytes, name).status();
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  motion::Status s = motion::read_stream_info(data, bytes.size()).status();
  if (s.ok()) s = motion::decode_stream(data, bytes.size()).status();
  return s;
}

TEST(MustFail, EveryFileFailsAsListed) {
  const std::vector<Entry> entries = read_manifest();
  ASSERT_FALSE(entries.empty());
  for (const Entry& e : entries) {
    SCOPED_TRACE(e.file);
    ASSERT_TRUE(ends_with(e.file, ".bvh") || ends_with(e.file, ".mot")) << "neither .bvh nor .mot";
    motion::StatusOr<std::string> bytes = motion::read_file((must_fail_dir() / e.file).string());
    ASSERT_TRUE(bytes.ok()) << bytes.status().message();
    const motion::Status s = first_failure(e.file, *bytes);
    const std::string now = e.file + "\t" + motion::error_code_name(s.code()) + "\t" +
                            std::to_string(static_cast<int>(s.code())) + "\t" + s.message();
    EXPECT_FALSE(s.ok()) << "no longer fails";
    EXPECT_EQ(static_cast<int>(s.code()), e.code) << "now: " << now;
    EXPECT_EQ(s.message().compare(0, e.prefix.size(), e.prefix), 0) << "now: " << now;
  }
}

// Every file of the folder is in the manifest once, and every entry names a file.
TEST(MustFail, TheManifestListsEveryFile) {
  std::set<std::string> listed;
  for (const Entry& e : read_manifest()) EXPECT_TRUE(listed.insert(e.file).second) << e.file << " listed twice";
  std::set<std::string> present;
  for (const auto& f : std::filesystem::directory_iterator(must_fail_dir())) {
    if (f.path().filename() != "MANIFEST.tsv") present.insert(f.path().filename().string());
  }
  for (const std::string& f : present) EXPECT_TRUE(listed.count(f)) << f << " is not in MANIFEST.tsv";
  for (const std::string& f : listed) EXPECT_TRUE(present.count(f)) << f << " is listed but missing";
}

}  // namespace
