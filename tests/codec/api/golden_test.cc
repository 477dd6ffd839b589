// Golden streams (docs/reliability.md, "Golden streams"): tests/data/golden/
// holds streams written by this format version from the project's own
// synthetic motion, and MANIFEST the FNV-1a hashes of what they decode to
// (whole, at wavelet level 1, and a tip's trajectory). Every later version
// must decode them to the same values, bit for bit: a failure here means a
// decoder changed what an old stream means.
//
// tests/data/golden/v2/ holds the streams of format version 2 (coder-1
// chunks, quality layers; docs/format.md 15), with its own MANIFEST. A layered
// stream's line adds the hashes of its layer-0 decodes (whole, at level 1).
//
// New recipes are added to kRecipes (kRecipesV2); `MOTION_GOLDEN_WRITE=1
// golden_test` writes the streams and manifest lines that are missing (never
// replaces one).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "../extension/shared/library_hash.h"
#include "motion/codec.h"
#include "motion/kinematics.h"
#include "motion/synth.h"
#include "motion/version.h"
#include "test_support.h"

namespace motion {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(MOTION_SOURCE_DIR) / "tests" / "data" / "golden";
const fs::path kDirV2 = kDir / "v2";

struct Recipe {
  const char* file;
  SynthStyle style;
  SynthAction action;
  int frames;
  CodecId codec;
  CodingMode mode;
  double value;  // step or bound
  int segment;
  int levels;  // progressive codecs, -1 default
  bool favour_speed = false;
  int ikbp_revision = 0;              // IKBP: 2 for revision 2's model (docs/format.md 10.7); 0 the default
  std::vector<int> layer_steps = {};  // FKBC, DWT: quality layers' steps (docs/format.md 15.3); empty: one layer
};

const Recipe kRecipes[] = {
    {"spblf_lossless_walk_cmu.mot", SynthStyle::kCmu, SynthAction::kWalk, 90, CodecId::kSpblf, CodingMode::kLossless, 0,
     32, -1},
    {"spblf_step_kick_bandai.mot", SynthStyle::kBandai, SynthAction::kKick, 66, CodecId::kSpblf, CodingMode::kStep, 0.5,
     32, -1},
    {"ikbp_lossless_kick_bandai.mot", SynthStyle::kBandai, SynthAction::kKick, 66, CodecId::kIkbp,
     CodingMode::kLossless, 0, 0, -1},
    {"ikbp_max_error_walk_cmu.mot", SynthStyle::kCmu, SynthAction::kWalk, 120, CodecId::kIkbp, CodingMode::kMaxError,
     0.2, 64, -1},
    {"ikbp_step_dance_bandai.mot", SynthStyle::kBandai, SynthAction::kDance, 80, CodecId::kIkbp, CodingMode::kStep, 0.5,
     32, -1},
    {"fkbc_step_walk_bandai.mot", SynthStyle::kBandai, SynthAction::kWalk, 96, CodecId::kFkbc, CodingMode::kStep, 0.5,
     64, 3},
    {"fkbc_max_error_walk_cmu.mot", SynthStyle::kCmu, SynthAction::kWalk, 120, CodecId::kFkbc, CodingMode::kMaxError,
     0.2, 0, -1},
    {"ibkf_step_dance_bandai.mot", SynthStyle::kBandai, SynthAction::kDance, 80, CodecId::kIbkf, CodingMode::kStep, 0.5,
     0, -1},
    {"dwt_step_kick_bandai.mot", SynthStyle::kBandai, SynthAction::kKick, 66, CodecId::kDwt, CodingMode::kStep, 0.5, 32,
     2},
};

// Version 2: every wavelet chunk that holds a band by coder 1 (favour_speed), and IKBP revision 2.
const Recipe kRecipesV2[] = {
    {"fkbc_step_walk_bandai_rans.mot", SynthStyle::kBandai, SynthAction::kWalk, 96, CodecId::kFkbc, CodingMode::kStep,
     0.5, 64, 3, true},
    {"fkbc_max_error_dance_cmu_rans.mot", SynthStyle::kCmu, SynthAction::kDance, 300, CodecId::kFkbc,
     CodingMode::kMaxError, 0.2, 0, -1, true},
    {"dwt_step_kick_bandai_rans.mot", SynthStyle::kBandai, SynthAction::kKick, 66, CodecId::kDwt, CodingMode::kStep,
     0.5, 32, 2, true},
    // Lossless channel chunks by coder 1 (docs/format.md 15.4): decode to the hashes of their
    // version-1 namesakes in tests/data/golden/.
    {"spblf_lossless_walk_cmu_rans.mot", SynthStyle::kCmu, SynthAction::kWalk, 90, CodecId::kSpblf,
     CodingMode::kLossless, 0, 32, -1, true},
    {"ikbp_lossless_kick_bandai_rans.mot", SynthStyle::kBandai, SynthAction::kKick, 66, CodecId::kIkbp,
     CodingMode::kLossless, 0, 0, -1, true},
    // IKBP revision 2 (docs/format.md, 10.7).
    {"ikbp_step_walk_bandai.mot", SynthStyle::kBandai, SynthAction::kWalk, 96, CodecId::kIkbp, CodingMode::kStep, 0.5,
     32, -1, false, 2},
    {"ikbp_max_error_walk_cmu.mot", SynthStyle::kCmu, SynthAction::kWalk, 120, CodecId::kIkbp, CodingMode::kMaxError,
     0.2, 64, -1, false, 2},
    // Quality layers (docs/format.md 15.3). The step recipe quantises as fkbc_step_walk_bandai.mot.
    {"fkbc_step_walk_bandai_layers.mot",
     SynthStyle::kBandai,
     SynthAction::kWalk,
     96,
     CodecId::kFkbc,
     CodingMode::kStep,
     0.5,
     64,
     3,
     false,
     0,
     {16, 4, 1}},
    {"fkbc_max_error_dance_cmu_layers.mot",
     SynthStyle::kCmu,
     SynthAction::kDance,
     300,
     CodecId::kFkbc,
     CodingMode::kMaxError,
     0.2,
     0,
     -1,
     false,
     0,
     {64, 1}},
    {"dwt_step_kick_bandai_layers_rans.mot",
     SynthStyle::kBandai,
     SynthAction::kKick,
     66,
     CodecId::kDwt,
     CodingMode::kStep,
     0.5,
     32,
     2,
     true,
     0,
     {8, 1}},
};

struct GoldenSet {
  fs::path dir;
  std::span<const Recipe> recipes;
  std::uint8_t version;
};
const GoldenSet kSets[] = {{kDir, kRecipes, 1}, {kDirV2, kRecipesV2, 2}};

std::uint64_t hash_values(const std::vector<double>& values) {
  std::uint64_t h = library::kFnvOffsetBasis;
  for (double v : values) {
    const auto bits = std::bit_cast<std::uint64_t>(v);
    unsigned char le[8];
    for (int i = 0; i < 8; ++i) le[i] = static_cast<unsigned char>(bits >> (8 * i));
    h = library::content_hash(le, 8, h);
  }
  return h;
}

std::string hex(std::uint64_t v) {
  std::ostringstream s;
  s << std::hex << v;
  return s.str();
}

// The joint whose trajectory is hashed: the first end effector's first End Site, else the end effector.
int trajectory_node(const Skeleton& sk) {
  const std::vector<int> ends = sk.end_effectors();
  if (ends.empty()) return 0;
  for (int c : sk.nodes[static_cast<std::size_t>(ends[0])].children) {
    if (sk.nodes[static_cast<std::size_t>(c)].is_end_site) return c;
  }
  return ends[0];
}

// "frames whole-hash level1-hash trajectory-hash" of a stream, as the manifest holds it.
StatusOr<std::string> fingerprint(const std::vector<std::uint8_t>& bytes) {
  MOTION_ASSIGN_OR_RETURN(StreamInfo info, read_stream_info(bytes.data(), bytes.size()));
  MOTION_ASSIGN_OR_RETURN(Clip whole, decode_stream(bytes.data(), bytes.size()));
  const int last = info.frames - 1;
  MOTION_ASSIGN_OR_RETURN(Clip level1, decode_stream_level(bytes.data(), bytes.size(), 1, 0, last));
  MOTION_ASSIGN_OR_RETURN(std::vector<Eigen::Vector3d> path,
                          decode_trajectory(bytes.data(), bytes.size(), trajectory_node(info.skeleton), 0, last));
  std::vector<double> xyz;
  for (const Eigen::Vector3d& p : path) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  std::string layers;
  if (info.layers > 1) {
    MOTION_ASSIGN_OR_RETURN(Clip base, decode_stream_level(bytes.data(), bytes.size(), 0, 0, last, 0));
    MOTION_ASSIGN_OR_RETURN(Clip base1, decode_stream_level(bytes.data(), bytes.size(), 1, 0, last, 0));
    layers = " " + hex(hash_values(base.values)) + " " + hex(hash_values(base1.values));
  }
  return std::to_string(info.frames) + " " + hex(hash_values(whole.values)) + " " + hex(hash_values(level1.values)) +
         " " + hex(hash_values(xyz)) + layers;
}

// file -> fingerprint, from MANIFEST ("# ..." lines are comments).
std::map<std::string, std::string> read_manifest(const fs::path& dir) {
  std::map<std::string, std::string> out;
  std::ifstream in(dir / "MANIFEST");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t space = line.find(' ');
    out[line.substr(0, space)] = line.substr(space + 1);
  }
  return out;
}

using motion_test::read_file;

StatusOr<std::vector<std::uint8_t>> encode_recipe(const Recipe& r) {
  EncodeOptions o;
  o.codec = r.codec;
  o.mode = r.mode;
  o.step = r.value;
  o.max_error = r.value;
  if (r.segment > 0) o.segment = r.segment;
  o.levels = r.levels;
  o.favour_speed = r.favour_speed;
  o.ikbp_revision = r.ikbp_revision;
  o.layers = static_cast<int>(std::max<std::size_t>(r.layer_steps.size(), 1));
  o.layer_steps = r.layer_steps;
  return encode_clip(synth_clip(r.style, r.action, r.frames), o);
}

TEST(Golden, EveryRecipeHasAStreamAndAManifestLine) {
  for (const GoldenSet& set : kSets) {
    std::map<std::string, std::string> manifest = read_manifest(set.dir);
    if (std::getenv("MOTION_GOLDEN_WRITE")) {
      std::ofstream out(set.dir / "MANIFEST", std::ios::app);
      for (const Recipe& r : set.recipes) {
        if (manifest.count(r.file) || fs::exists(set.dir / r.file)) continue;
        StatusOr<std::vector<std::uint8_t>> bytes = encode_recipe(r);
        ASSERT_TRUE(bytes.ok()) << r.file << ": " << bytes.status().message();
        std::ofstream(set.dir / r.file, std::ios::binary)
            .write(reinterpret_cast<const char*>(bytes->data()), static_cast<std::streamsize>(bytes->size()));
        StatusOr<std::string> f = fingerprint(*bytes);
        ASSERT_TRUE(f.ok()) << r.file << ": " << f.status().message();
        out << r.file << " " << *f << "\n";
        manifest[r.file] = *f;
      }
    }
    for (const Recipe& r : set.recipes) {
      EXPECT_EQ(manifest.count(r.file), 1u) << r.file << " is not in " << (set.dir / "MANIFEST");
      EXPECT_TRUE(fs::exists(set.dir / r.file)) << r.file;
    }
  }
}

// The promise: every golden stream decodes, whole, at level 1 and as a trajectory, to the values it did.
TEST(Golden, StreamsDecodeToTheirRecordedValues) {
  for (const GoldenSet& set : kSets) {
    const std::map<std::string, std::string> manifest = read_manifest(set.dir);
    ASSERT_GE(manifest.size(), set.recipes.size()) << set.dir;
    for (const auto& [file, expected] : manifest) {
      const std::vector<std::uint8_t> bytes = read_file(set.dir / file);
      ASSERT_GT(bytes.size(), 4u) << file;
      EXPECT_EQ(bytes[4], set.version) << file << " is not a stream of format version " << int{set.version};
      StatusOr<std::string> f = fingerprint(bytes);
      ASSERT_TRUE(f.ok()) << file << ": " << f.status().message();
      EXPECT_EQ(*f, expected) << file << " decodes to other values than when it was written";
    }
  }
}

// Version 2's favour_speed streams hold coder-1 chunks (what they are there to pin down).
TEST(Golden, Version2StreamsHoldRansChunks) {
  for (const Recipe& r : kRecipesV2) {
    if (!r.favour_speed) continue;
    const std::vector<std::uint8_t> bytes = read_file(kDirV2 / r.file);
    StatusOr<StreamInfo> info = read_stream_info(bytes.data(), bytes.size());
    ASSERT_TRUE(info.ok()) << r.file << ": " << info.status().message();
    int rans = 0;
    for (const ChunkInfo& c : info->chunks) rans += c.coder == 1 ? 1 : 0;
    EXPECT_GT(rans, 0) << r.file;
  }
}

// A lossless stream of coder-1 chunks decodes to the very values of its
// version-1 namesake (coder 0): the coder changes the bytes, not the values.
TEST(Golden, LosslessRansStreamsDecodeAsTheirVersion1Namesakes) {
  const std::map<std::string, std::string> v1 = read_manifest(kDir);
  const std::map<std::string, std::string> v2 = read_manifest(kDirV2);
  for (const char* name : {"spblf_lossless_walk_cmu", "ikbp_lossless_kick_bandai"}) {
    const std::string one = std::string(name) + ".mot";
    const std::string rans = std::string(name) + "_rans.mot";
    ASSERT_TRUE(v1.count(one) && v2.count(rans)) << name;
    EXPECT_EQ(v2.at(rans), v1.at(one)) << name;
  }
}

// A layered stream at full quality decodes as its single-layer namesake (the
// layers only split the same coefficients), and its layer 0 is coarser.
TEST(Golden, LayeredStreamsDecodeAtFullQualityAsTheirSingleLayerNamesakes) {
  const std::map<std::string, std::string> v1 = read_manifest(kDir);
  const std::map<std::string, std::string> v2 = read_manifest(kDirV2);
  ASSERT_TRUE(v1.count("fkbc_step_walk_bandai.mot") && v2.count("fkbc_step_walk_bandai_layers.mot"));
  const std::string one = v1.at("fkbc_step_walk_bandai.mot");
  const std::string layered = v2.at("fkbc_step_walk_bandai_layers.mot");
  EXPECT_EQ(layered.substr(0, one.size()), one);
  EXPECT_GT(layered.size(), one.size());
}

}  // namespace
}  // namespace motion
