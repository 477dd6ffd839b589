// The BVH reader and writer over the real corpus (../shared/corpus): every
// file parses, write -> read gives the same doubles bit for bit and the same
// skeleton, a second write repeats the first byte for byte, the position rule
// is the one docs/bvh.md predicts, and the counts match what the files say.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "motion/bvh.h"
#include "test_support.h"

namespace {

using motion::Clip;

std::string folder_of(const std::string& path) { return std::filesystem::path(path).parent_path().filename().string(); }
std::string file_of(const std::string& path) { return std::filesystem::path(path).filename().string(); }

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Same doubles, bit for bit (-0 differs from 0), reporting the first difference.
::testing::AssertionResult same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "sizes " << a.size() << " and " << b.size();
  if (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0)
    return ::testing::AssertionSuccess();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (bits(a[i]) != bits(b[i])) {
      return ::testing::AssertionFailure() << "value " << i << ": " << a[i] << " (0x" << std::hex << bits(a[i])
                                           << ") vs " << b[i] << " (0x" << bits(b[i]) << ")";
    }
  }
  return ::testing::AssertionFailure() << "memcmp differs but no value does";
}

// Offsets and frame time compared bit for bit as well (same_as uses ==).
::testing::AssertionResult same_offset_bits(const motion::Skeleton& a, const motion::Skeleton& b) {
  if (a.nodes.size() != b.nodes.size()) return ::testing::AssertionFailure() << "node counts differ";
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (bits(a.nodes[i].offset[k]) != bits(b.nodes[i].offset[k])) {
        return ::testing::AssertionFailure() << "node " << a.nodes[i].name << " offset " << k;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

struct Loaded {
  std::string path;
  std::string text;
  Clip clip;
};

// Every corpus file, read and parsed once for all the tests below.
const std::vector<Loaded>& corpus() {
  static const std::vector<Loaded> loaded = [] {
    std::vector<Loaded> out;
    for (const std::string& path : motion_test::corpus_files()) {
      Loaded l;
      l.path = path;
      auto text = motion::read_file(path);
      if (text.ok()) l.text = std::move(text).value();
      auto clip = motion::parse_bvh(l.text, path);
      if (clip.ok()) l.clip = std::move(clip).value();
      out.push_back(std::move(l));
    }
    return out;
  }();
  return loaded;
}

TEST(BvhCorpus, HasTheExpectedFiles) {
  MOTION_REQUIRE_CORPUS();
  std::map<std::string, int> per_folder;
  for (const std::string& f : motion_test::corpus_files()) ++per_folder[folder_of(f)];
  EXPECT_EQ(per_folder["bandai1"], 174);
  EXPECT_EQ(per_folder["cmu"], 1);
  EXPECT_EQ(per_folder["exporters"], 3);
  EXPECT_EQ(motion_test::corpus_files().size(), 178u);
}

TEST(BvhCorpus, EveryFileParses) {
  MOTION_REQUIRE_CORPUS();
  for (const std::string& path : motion_test::corpus_files()) {
    auto r = motion::read_bvh_file(path);
    EXPECT_TRUE(r.ok()) << r.status().message();
    if (!r.ok()) continue;
    EXPECT_GE(r->frames, 1) << path;
    EXPECT_GT(r->frame_time, 0.0) << path;
    EXPECT_EQ(r->values.size(), static_cast<std::size_t>(r->frames) * static_cast<std::size_t>(r->channel_count()))
        << path;
    for (double v : r->values) {
      ASSERT_TRUE(std::isfinite(v)) << path;
    }
  }
}

// An independent reading of the numbers: after the "Frame Time:" line, every
// whitespace-separated token through strtod (the C locale; tests never change it).
TEST(BvhCorpus, ValuesMatchAnIndependentReading) {
  MOTION_REQUIRE_CORPUS();
  for (const Loaded& l : corpus()) {
    SCOPED_TRACE(l.path);
    std::size_t ft = l.text.find("Frame Time");
    ASSERT_NE(ft, std::string::npos);
    std::size_t nl = l.text.find('\n', ft);
    ASSERT_NE(nl, std::string::npos);
    std::vector<double> expected;
    expected.reserve(l.clip.values.size());
    const char* p = l.text.c_str() + nl + 1;
    while (true) {
      char* end = nullptr;
      double v = std::strtod(p, &end);
      if (end == p) break;
      expected.push_back(v);
      p = end;
    }
    while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') ++p;
    EXPECT_EQ(*p, '\0') << "strtod stopped before the end of the file";
    EXPECT_TRUE(same_bits(l.clip.values, expected));
  }
}

TEST(BvhCorpus, WriteReadIsBitExactAndWriteIsStable) {
  MOTION_REQUIRE_CORPUS();
  for (const Loaded& l : corpus()) {
    SCOPED_TRACE(l.path);
    ASSERT_GT(l.clip.frames, 0);
    const std::string first = motion::format_bvh(l.clip);
    auto again = motion::parse_bvh(first, l.path + " (written)");
    ASSERT_TRUE(again.ok()) << again.status().message();
    EXPECT_TRUE(again->skeleton.same_as(l.clip.skeleton));
    EXPECT_TRUE(same_offset_bits(again->skeleton, l.clip.skeleton));
    EXPECT_EQ(again->frames, l.clip.frames);
    EXPECT_EQ(bits(again->frame_time), bits(l.clip.frame_time));
    EXPECT_TRUE(same_bits(again->values, l.clip.values));
    EXPECT_EQ(again->position_rule, l.clip.position_rule);
    const std::string second = motion::format_bvh(*again);
    EXPECT_TRUE(second == first) << "the second write differs from the first (" << second.size() << " vs "
                                 << first.size() << " bytes)";
    // The writer's own dialect: tab indentation, "\n" line ends, no CR.
    EXPECT_EQ(first.find('\r'), std::string::npos);
    EXPECT_EQ(first.rfind("HIERARCHY\nROOT ", 0), 0u);
  }
}

TEST(BvhCorpus, PositionRule) {
  MOTION_REQUIRE_CORPUS();
  for (const Loaded& l : corpus()) {
    SCOPED_TRACE(l.path);
    const std::string folder = folder_of(l.path);
    const motion::PositionRule expected =
        folder == "bandai1" ? motion::PositionRule::kReplace : motion::PositionRule::kAdd;
    EXPECT_STREQ(motion::position_rule_name(l.clip.position_rule), motion::position_rule_name(expected));
    EXPECT_EQ(motion::detect_position_rule(l.clip), expected);
    // The override wins over the rule.
    motion::BvhReadOptions opt;
    opt.position_rule =
        expected == motion::PositionRule::kAdd ? motion::PositionRule::kReplace : motion::PositionRule::kAdd;
    auto forced = motion::parse_bvh(l.text, l.path, opt);
    ASSERT_TRUE(forced.ok());
    EXPECT_EQ(forced->position_rule, *opt.position_rule);
  }
}

// The declared "Frames:" count of a file's text.
int declared_frames(const std::string& text) {
  std::size_t at = text.find("Frames:");
  if (at == std::string::npos) return -1;
  return std::atoi(text.c_str() + at + 7);
}

TEST(BvhCorpus, Bandai1Counts) {
  MOTION_REQUIRE_CORPUS();
  int seen = 0;
  for (const Loaded& l : corpus()) {
    if (folder_of(l.path) != "bandai1") continue;
    SCOPED_TRACE(l.path);
    ++seen;
    const motion::Skeleton& sk = l.clip.skeleton;
    // The README's 21 joints plus the file's own root, joint_Root.
    EXPECT_EQ(sk.joint_count(), 22);
    EXPECT_EQ(sk.node_count(), 27);  // 22 joints + 5 End Sites
    EXPECT_EQ(sk.nodes[0].name, "joint_Root");
    EXPECT_EQ(sk.nodes[1].name, "Hips");
    EXPECT_EQ(sk.roots(), std::vector<int>{0});
    EXPECT_EQ(l.clip.channel_count(), 22 * 6);
    for (const motion::Node& n : sk.nodes) {
      if (n.is_end_site) {
        // Most End Sites are at 0 0 0 as the README says, but 11 clips put
        // them at 5 or 10 units along x: only the naming is common to all.
        EXPECT_EQ(n.name, sk.nodes[static_cast<std::size_t>(n.parent)].name + "_end");
        continue;
      }
      ASSERT_EQ(n.channels.size(), 6u) << n.name;
      EXPECT_EQ(n.channels[0], motion::Channel::kXposition);
      EXPECT_EQ(n.channels[3], motion::Channel::kZrotation);
      EXPECT_EQ(n.channels[4], motion::Channel::kXrotation);
      EXPECT_EQ(n.channels[5], motion::Channel::kYrotation);
    }
    EXPECT_EQ(sk.end_effectors().size(), 5u);  // head, hands, feet
    EXPECT_EQ(l.clip.frames, declared_frames(l.text));
    EXPECT_NEAR(l.clip.frame_time, 1.0 / 30.0, 1e-6);
  }
  EXPECT_EQ(seen, 174);
}

TEST(BvhCorpus, CmuCounts) {
  MOTION_REQUIRE_CORPUS();
  bool found = false;
  for (const Loaded& l : corpus()) {
    if (file_of(l.path) != "01_01.bvh") continue;
    found = true;
    const motion::Skeleton& sk = l.clip.skeleton;
    EXPECT_EQ(sk.joint_count(), 31);
    EXPECT_EQ(sk.node_count(), 31 + 7);
    EXPECT_EQ(l.clip.frames, 2752);
    EXPECT_EQ(l.clip.channel_count(), 6 + 30 * 3);
    EXPECT_EQ(l.clip.frame_time, 0.0083333);  // written ".0083333"
    EXPECT_EQ(sk.nodes[0].name, "Hips");
    // Zero-length links: LHipJoint's OFFSET is 0 0 0.
    int lhip = sk.find("LHipJoint");
    ASSERT_GE(lhip, 0);
    EXPECT_EQ(sk.link_length(lhip), 0.0);
    EXPECT_EQ(sk.end_effectors().size(), 7u);  // toes, head, fingers, thumbs
  }
  EXPECT_TRUE(found);
}

TEST(BvhCorpus, ExporterCounts) {
  MOTION_REQUIRE_CORPUS();
  struct Want {
    const char* file;
    int joints;
    int end_sites;
    int frames;
  };
  const Want wants[] = {{"freebvh.bvh", 55, 15, 69}, {"mocapbank.bvh", 19, 5, 455}, {"sinusoidal.bvh", 4, 0, 120}};
  int found = 0;
  for (const Loaded& l : corpus()) {
    for (const Want& w : wants) {
      if (file_of(l.path) != w.file) continue;
      SCOPED_TRACE(w.file);
      ++found;
      EXPECT_EQ(l.clip.skeleton.joint_count(), w.joints);
      EXPECT_EQ(l.clip.skeleton.node_count() - l.clip.skeleton.joint_count(), w.end_sites);
      EXPECT_EQ(l.clip.frames, w.frames);
    }
  }
  EXPECT_EQ(found, 3);
  for (const Loaded& l : corpus()) {
    if (file_of(l.path) == "sinusoidal.bvh") {
      // child3 is a leaf JOINT without an End Site: an end effector all the same.
      int leaf = l.clip.skeleton.find("child3");
      ASSERT_GE(leaf, 0);
      EXPECT_EQ(l.clip.skeleton.end_effectors(), std::vector<int>{leaf});
      EXPECT_EQ(l.clip.frame_time, 0.016666666666666666);
    }
    if (file_of(l.path) == "mocapbank.bvh") {
      EXPECT_NE(l.text.find("\r\n"), std::string::npos);  // the CRLF file of the corpus
      EXPECT_NE(l.text.find("Frames:\t"), std::string::npos);
    }
    if (file_of(l.path) == "freebvh.bvh") {
      EXPECT_EQ(l.clip.skeleton.nodes[0].name, "mixamorig:Hips");  // a ':' in joint names
    }
  }
}

TEST(BvhCorpus, WriteThroughFilesRoundTrips) {
  MOTION_REQUIRE_CORPUS();
  // One file of each folder through write_bvh_file / read_bvh_file.
  std::map<std::string, const Loaded*> one;
  for (const Loaded& l : corpus()) one.emplace(folder_of(l.path), &l);
  const std::string tmp =
      (std::filesystem::temp_directory_path() / ("bvh_corpus_test_" + std::to_string(::getpid()) + ".bvh")).string();
  for (const auto& [folder, l] : one) {
    SCOPED_TRACE(l->path);
    ASSERT_TRUE(motion::write_bvh_file(l->clip, tmp).ok());
    auto back = motion::read_bvh_file(tmp);
    ASSERT_TRUE(back.ok()) << back.status().message();
    EXPECT_TRUE(same_bits(back->values, l->clip.values));
    EXPECT_TRUE(back->skeleton.same_as(l->clip.skeleton));
  }
  std::filesystem::remove(tmp);
}

}  // namespace
