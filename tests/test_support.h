// Shared helpers for the unit tests: where the corpus is, and its files.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "motion/codec.h"
#include "motion/skeleton.h"

namespace motion_test {

// Appends a joint (or ROOT when parent is -1) to a hand-built skeleton; returns its index.
inline int add_joint(motion::Skeleton* sk, const std::string& name, int parent, double x, double y, double z,
                     std::vector<motion::Channel> channels) {
  motion::Node n;
  n.name = name;
  n.parent = parent;
  n.offset = Eigen::Vector3d(x, y, z);
  n.channels = std::move(channels);
  sk->nodes.push_back(n);
  return sk->node_count() - 1;
}

// A clip of `rows` (one per frame, channel values) on `sk`, which is finalized here.
inline motion::Clip make_clip(motion::Skeleton sk, const std::vector<std::vector<double>>& rows,
                              motion::PositionRule rule = motion::PositionRule::kAdd) {
  motion::Clip clip;
  clip.skeleton = std::move(sk);
  clip.skeleton.finalize();
  clip.frame_time = 1.0 / 30.0;
  clip.frames = static_cast<int>(rows.size());
  clip.position_rule = rule;
  for (const std::vector<double>& r : rows) {
    EXPECT_EQ(static_cast<int>(r.size()), clip.skeleton.channel_count()) << "test row has the wrong length";
    std::vector<double> row = r;
    row.resize(static_cast<std::size_t>(clip.skeleton.channel_count()), 0.0);
    clip.values.insert(clip.values.end(), row.begin(), row.end());
  }
  return clip;
}

// Appends an End Site below `parent`, named "<parent>_end"; returns its index.
inline int add_end_site(motion::Skeleton* sk, int parent, double x, double y, double z) {
  motion::Node n;
  n.name = sk->nodes[static_cast<std::size_t>(parent)].name + "_end";
  n.parent = parent;
  n.is_end_site = true;
  n.offset = Eigen::Vector3d(x, y, z);
  sk->nodes.push_back(n);
  return sk->node_count() - 1;
}

// The bytes of file `p` (none when it cannot be read).
inline std::vector<std::uint8_t> read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// encode_clip's bytes; a failure is reported (and gives no bytes).
inline std::vector<std::uint8_t> encode_ok(const motion::Clip& clip, const motion::EncodeOptions& o,
                                           motion::EncodeReport* r = nullptr) {
  motion::StatusOr<std::vector<std::uint8_t>> s = motion::encode_clip(clip, o, r);
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.ok() ? *s : std::vector<std::uint8_t>();
}

// Same frame count and bit-identical values.
inline bool same_values(const motion::Clip& a, const motion::Clip& b) {
  return a.frames == b.frames && a.values.size() == b.values.size() &&
         std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)) == 0;
}

// ../shared/corpus beside the checkout, or "" when it is missing.
inline std::string corpus_dir() {
  std::filesystem::path p(MOTION_CORPUS_DIR);
  std::error_code ec;
  return std::filesystem::is_directory(p, ec) ? p.string() : std::string();
}

// Under CI: the variable CI set to anything non-empty (CI=true, CI=1, ...), as CI
// services set it and .ci/run does. There a missing corpus fails instead of skipping.
inline bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && ci[0] != '\0';
}

// MOTION_CORPUS_STRIDE=N (N > 1): the whole-corpus sweeps take every Nth file
// only. scripts/test sets it for the sanitizer run, where they are 10x slower;
// the release run takes every file.
inline std::size_t corpus_stride() {
  const char* s = std::getenv("MOTION_CORPUS_STRIDE");
  const long n = s ? std::strtol(s, nullptr, 10) : 1;
  return n > 1 ? static_cast<std::size_t>(n) : 1u;
}

// Every .bvh file of the corpus, sorted.
inline std::vector<std::string> corpus_files() {
  std::vector<std::string> files;
  std::string dir = corpus_dir();
  if (dir.empty()) return files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace motion_test

// Skips the test when the corpus is missing; fails instead under CI (in_ci()).
#define MOTION_REQUIRE_CORPUS()                                                                      \
  do {                                                                                               \
    if (motion_test::corpus_dir().empty()) {                                                         \
      if (motion_test::in_ci()) FAIL() << "CI is set but the corpus is missing: " MOTION_CORPUS_DIR; \
      GTEST_SKIP() << "corpus not found at " MOTION_CORPUS_DIR;                                      \
    }                                                                                                \
  } while (0)
