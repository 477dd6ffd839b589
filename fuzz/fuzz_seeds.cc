// Writes the fuzz targets' seed corpora (docs/reliability.md, "Fuzzing").
//
//   fuzz_seeds OUT_DIR [CORPUS_DIR]
//
// OUT_DIR/<target>/ gets, for bvh: the project's synthetic clips (a few frames
// each) and the first frames of the corpus's BVH files with their hierarchy
// text kept verbatim (so every exporter's dialect is seeded); for stream: the
// streams the encoder makes of those clips in every codec and mode, behind
// the target's 8-byte prefix; for sql and library: inputs of their formats
// around the same streams and BVH; for roundtrip: deterministic random bytes.
// The hostile classes of issue 19 (docs/reliability.md, "Resource bounds") are
// seeded too: wide skeletons (a root with 32 or 33 children, each with an End
// Site: IKBP's most end effectors and one over) as BVH and in every stream
// mode, and static clips (every value 0: 50 to 120 decoded values per stream
// byte) as BVH, as streams of every codec and as the sql target's payloads.
// Written at test time into the build directory, never into the source tree:
// the corpus's clips must not be copied into the repository.
//
// Without CORPUS_DIR (or when it is not a folder) only the synthetic clips are
// seeded, and it says so ("skip: ..."); under CI (CI set to anything non-empty)
// that fails (exit 1), as does a corpus that gives no seed or a corpus file
// that cannot be read or parsed: the corpus seeds are never left out silently.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "motion/bvh.h"
#include "motion/codec.h"
#include "motion/synth.h"

namespace fs = std::filesystem;

namespace {

using Bytes = std::vector<std::uint8_t>;

struct Source {
  std::string name;
  motion::Clip clip;  // parsed, at most kStreamFrames frames
  std::string bvh;    // BVH text of at most kBvhFrames frames
};

constexpr int kBvhFrames = 4;
constexpr int kStreamFrames = 24;

std::uint64_t rng_state = 0x9E3779B97F4A7C15ull;
std::uint64_t next_random() {
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 7;
  rng_state ^= rng_state << 17;
  return rng_state;
}

void write_file(const fs::path& path, const Bytes& b) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}
void write_file(const fs::path& path, const std::string& s) { write_file(path, Bytes(s.begin(), s.end())); }

motion::Clip first_frames(const motion::Clip& clip, int frames) {
  motion::Clip out = clip;
  out.frames = std::min(frames, clip.frames);
  out.values.resize(static_cast<std::size_t>(out.frames) * static_cast<std::size_t>(out.channel_count()));
  return out;
}

// The text up to MOTION verbatim, then the first `frames` rows (the file's own dialect).
std::string slice_bvh_text(const std::string& text, int frames) {
  const std::size_t motion = text.find("MOTION");
  if (motion == std::string::npos) return text.substr(0, 4096);
  std::string out = text.substr(0, motion) + "MOTION\nFrames: " + std::to_string(frames) + "\n";
  std::size_t at = text.find("Frame Time", motion);
  if (at == std::string::npos) return out;
  int lines = 0;
  while (at < text.size() && lines <= frames) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(at, end - at + 1);
    out += line;
    if (line.find_first_not_of(" \t\r\n") != std::string::npos) ++lines;
    at = end + 1;
  }
  return out;
}

// What sources() took from the corpus: the files it seeded, and the ones it left out.
struct CorpusUse {
  bool found = false;
  int seeded = 0;
  std::vector<std::string> left_out;  // "path: why"
};

std::vector<Source> sources(const std::string& corpus_dir, CorpusUse* use) {
  std::vector<Source> out;
  for (const motion::SynthClip& s : motion::builtin_clips()) {
    out.push_back({s.name, first_frames(s.clip, kStreamFrames), motion::format_bvh(first_frames(s.clip, kBvhFrames))});
  }
  out.push_back({"kick_cmu", motion::synth_clip(motion::SynthStyle::kCmu, motion::SynthAction::kKick, 9), ""});
  out.back().bvh = motion::format_bvh(out.back().clip);
  out.push_back({"dance_cmu", motion::synth_clip(motion::SynthStyle::kCmu, motion::SynthAction::kDance, 1), ""});
  out.back().bvh = motion::format_bvh(out.back().clip);
  if (corpus_dir.empty() || !fs::is_directory(corpus_dir)) return out;
  use->found = true;
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(corpus_dir)) {
    if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  // Every exporter's dialect: all files outside bandai1, and a few of bandai1's.
  int bandai = 0;
  for (const fs::path& p : files) {
    if (p.parent_path().filename() == "bandai1" && bandai++ % 25 != 0) continue;
    motion::StatusOr<std::string> text = motion::read_file(p.string());
    if (!text.ok()) {
      use->left_out.push_back(p.string() + ": " + text.status().message());
      continue;
    }
    motion::StatusOr<motion::Clip> clip = motion::parse_bvh(*text, p.string());
    if (!clip.ok()) {
      use->left_out.push_back(p.string() + ": " + clip.status().message());
      continue;
    }
    ++use->seeded;
    out.push_back(
        {"corpus_" + p.stem().string(), first_frames(*clip, kStreamFrames), slice_bvh_text(*text, kBvhFrames)});
  }
  return out;
}

// A root with `tips` children, each with an End Site, and a few frames of motion.
std::string wide_bvh(int tips, int frames) {
  std::string out =
      "HIERARCHY\nROOT root\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
      "Yrotation\n";
  for (int t = 0; t < tips; ++t) {
    out += "  JOINT j" + std::to_string(t) + "\n  {\n    OFFSET " + std::to_string(t % 7 - 3) + " 2 " +
           std::to_string(t % 5 - 2) + "\n    CHANNELS 3 Zrotation Xrotation Yrotation\n" +
           "    End Site\n    {\n      OFFSET 0 1 0\n    }\n  }\n";
  }
  out += "}\nMOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.033333\n";
  for (int f = 0; f < frames; ++f) {
    out += std::to_string(f) + " 90 0 0 0 0";
    for (int c = 0; c < 3 * tips; ++c) out += " " + std::to_string((f * 7 + c * 3) % 41 - 20);
    out += "\n";
  }
  return out;
}

// A chain of `joints` joints whose every channel is 0 in every frame.
std::string static_bvh(int joints, int frames) {
  std::string out =
      "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation\n";
  for (int j = 1; j < joints; ++j)
    out += "JOINT j" + std::to_string(j) + "\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
  out += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int j = 0; j < joints; ++j) out += "}\n";
  out += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.033333\n";
  std::string row = "0";
  for (int c = 1; c < 3 + 3 * joints; ++c) row += " 0";
  for (int f = 0; f < frames; ++f) out += row + "\n";
  return out;
}

// The hostile sources: text, then its clip. 6 frames: IKBP's inverse kinematics at 32 tips
// makes each frame cost as much as a few hundred of a corpus clip's under ASan.
constexpr int kWideFrames = 6;
std::vector<Source> hostile_sources() {
  std::vector<Source> out;
  for (int tips : {32, 33}) {
    const std::string name = "wide" + std::to_string(tips);
    motion::StatusOr<motion::Clip> clip = motion::parse_bvh(wide_bvh(tips, kWideFrames), name);
    if (clip.ok()) out.push_back({name, std::move(clip).value(), wide_bvh(tips, kBvhFrames)});
  }
  return out;
}

// A static 30-joint chain of 480 frames (2 segments) in every codec, lossless and in step
// mode, at the default segment length: the streams decode to 50 to 120 values per byte.
// (Each seed takes the stream target 0.5 to 2 s under ASan, IKBP the most, against its 10 s
// limit; longer clips come near it.)
constexpr int kStaticFrames = 480;
constexpr int kStaticJoints = 30;

struct Mode {
  const char* name;
  motion::CodecId codec;
  motion::CodingMode mode;
  int segment;
  int levels;
  bool favour_speed = false;  // format version 2: wavelet and lossless chunks by coder 1
  int layers = 0;             // format version 2: quality layers (the default steps)
};

const Mode kModes[] = {
    {"spblf_lossless", motion::CodecId::kSpblf, motion::CodingMode::kLossless, 8, -1},
    {"spblf_step", motion::CodecId::kSpblf, motion::CodingMode::kStep, 8, -1},
    {"spblf_maxerr", motion::CodecId::kSpblf, motion::CodingMode::kMaxError, 12, -1},
    {"ikbp_lossless", motion::CodecId::kIkbp, motion::CodingMode::kLossless, 8, -1},
    {"ikbp_step", motion::CodecId::kIkbp, motion::CodingMode::kStep, 8, -1},
    {"ikbp_maxerr", motion::CodecId::kIkbp, motion::CodingMode::kMaxError, 8, -1},
    {"fkbc_lossless", motion::CodecId::kFkbc, motion::CodingMode::kLossless, 8, -1},
    {"fkbc_step", motion::CodecId::kFkbc, motion::CodingMode::kStep, 8, 2},
    {"fkbc_maxerr", motion::CodecId::kFkbc, motion::CodingMode::kMaxError, 16, 3},
    {"dwt_lossless", motion::CodecId::kDwt, motion::CodingMode::kLossless, 8, -1},
    {"dwt_step", motion::CodecId::kDwt, motion::CodingMode::kStep, 8, 1},
    {"dwt_maxerr", motion::CodecId::kDwt, motion::CodingMode::kMaxError, 8, 2},
    {"fkbc_step_rans", motion::CodecId::kFkbc, motion::CodingMode::kStep, 8, 2, true},
    {"fkbc_maxerr_rans", motion::CodecId::kFkbc, motion::CodingMode::kMaxError, 16, 3, true},
    {"dwt_step_rans", motion::CodecId::kDwt, motion::CodingMode::kStep, 8, 1, true},
    {"fkbc_step_layers", motion::CodecId::kFkbc, motion::CodingMode::kStep, 8, 2, false, 3},
    {"fkbc_maxerr_layers_rans", motion::CodecId::kFkbc, motion::CodingMode::kMaxError, 16, 3, true, 2},
    {"ibkf_lossless", motion::CodecId::kIbkf, motion::CodingMode::kLossless, 8, -1},
    {"spblf_lossless_rans", motion::CodecId::kSpblf, motion::CodingMode::kLossless, 8, -1, true},
    {"ikbp_lossless_rans", motion::CodecId::kIkbp, motion::CodingMode::kLossless, 12, -1, true},
    {"ibkf_step", motion::CodecId::kIbkf, motion::CodingMode::kStep, 12, -1},
    {"ibkf_maxerr", motion::CodecId::kIbkf, motion::CodingMode::kMaxError, 12, -1},
};

Bytes encode(const motion::Clip& clip, const Mode& m) {
  motion::EncodeOptions o;
  o.codec = m.codec;
  o.mode = m.mode;
  o.step = 0.5;
  o.segment = m.segment;
  o.levels = m.levels;
  o.favour_speed = m.favour_speed;
  o.layers = m.layers;
  motion::StatusOr<Bytes> s = motion::encode_clip(clip, o);
  return s.ok() ? std::move(s).value() : Bytes();
}

const char* const kOptions[] = {
    "",
    "{}",
    "{\"codec\":\"spblf\",\"lossless\":true,\"segment\":4}",
    "{\"codec\":\"ikbp\",\"max_error\":0.1,\"segment\":8,\"shell\":1,\"lambda\":0.5}",
    "{\"codec\":\"fkbc\",\"step\":0.5,\"levels\":2,\"segment\":8}",
    "{\"codec\":\"fkbc\",\"step\":1,\"roi_joints\":[\"Hips\"],\"roi_frames\":[[0,3]],\"levels\":1,\"segment\":2}",
    "{\"codec\":\"dwt\",\"max_error\":0.5,\"levels\":1,\"segment\":4}",
    "{\"codec\":\"ibkf\",\"step\":1}",
    "{\"codec\":\"spblf\",\"step\":0.25}",
    "{\"codec\":\"fkbc\",\"step\":0.5,\"levels\":2,\"segment\":8,\"favour_speed\":true}",
    "{\"codec\":\"fkbc\",\"step\":0.5,\"levels\":2,\"segment\":8,\"layers\":2,\"layer_steps\":[8,1]}",
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: fuzz_seeds OUT_DIR [CORPUS_DIR]\n";
    return 2;
  }
  const fs::path out = argv[1];
  const std::string corpus = argc > 2 ? argv[2] : "";
  for (const char* t : {"bvh", "stream", "roundtrip", "sql", "library"}) {
    fs::remove_all(out / t);
    fs::create_directories(out / t);
  }
  CorpusUse use;
  std::vector<Source> src = sources(corpus, &use);
  const std::vector<Source> wide = hostile_sources();
  src.insert(src.end(), wide.begin(), wide.end());
  const char* ci = std::getenv("CI");
  const bool in_ci = ci != nullptr && ci[0] != '\0';
  bool corpus_ok = true;
  if (!use.found) {
    std::cout << "skip: fuzz_seeds: no corpus folder at '" << corpus << "': synthetic seeds only\n";
    corpus_ok = false;
  } else if (use.seeded == 0 || !use.left_out.empty()) {
    std::cout << "fuzz_seeds: " << use.seeded << " corpus files seeded, " << use.left_out.size() << " left out\n";
    for (const std::string& l : use.left_out) std::cout << "fuzz_seeds: left out " << l << "\n";
    corpus_ok = false;
  }
  int counts[5] = {0, 0, 0, 0, 0};

  // bvh
  for (const Source& s : src) {
    write_file(out / "bvh" / (s.name + ".bvh"), s.bvh);
    ++counts[0];
  }
  write_file(out / "bvh" / "static.bvh", static_bvh(3, 600));  // under the target's 16 KB
  ++counts[0];

  // stream: 8-byte prefix (fuzz_stream.cc) + every codec and mode of every source.
  std::vector<Bytes> streams;
  for (const Source& s : src) {
    for (const Mode& m : kModes) {
      Bytes b = encode(s.clip, m);
      if (b.empty()) continue;
      const int frames = s.clip.frames;
      const std::uint8_t from = static_cast<std::uint8_t>(next_random() % (frames + 2));
      const std::uint8_t to = static_cast<std::uint8_t>(from + next_random() % (frames + 2));
      Bytes seed = {0xFF,
                    0x01,
                    from,
                    0,
                    to,
                    0,
                    static_cast<std::uint8_t>(next_random() % 4),
                    static_cast<std::uint8_t>(next_random())};
      seed.insert(seed.end(), b.begin(), b.end());
      write_file(out / "stream" / (s.name + "_" + m.name), seed);
      ++counts[1];
      streams.push_back(std::move(b));
    }
  }

  // stream and sql: the static clip in every codec, lossless and step mode.
  std::vector<Bytes> statics;
  motion::StatusOr<motion::Clip> still = motion::parse_bvh(static_bvh(kStaticJoints, kStaticFrames), "static");
  for (const Mode& m : kModes) {  // no next_random() here: the other seeds stay as they were
    if (!still.ok() || m.mode == motion::CodingMode::kMaxError) continue;
    motion::EncodeOptions o;
    o.codec = m.codec;
    o.mode = m.mode;
    o.step = 0.5;
    motion::StatusOr<Bytes> b = motion::encode_clip(*still, o);
    if (!b.ok()) continue;
    const auto k = static_cast<std::uint8_t>(statics.size());
    Bytes seed = {0xFF, 0x01, k, 0x01, 0xC0, 0x01, static_cast<std::uint8_t>(k % 4), k};  // frames 255 + k .. 447
    seed.insert(seed.end(), b->begin(), b->end());
    write_file(out / "stream" / (std::string("static_") + m.name), seed);
    ++counts[1];
    statics.push_back(std::move(b).value());
  }

  // roundtrip: FuzzedDataProvider input, random bytes of several lengths.
  for (int i = 0; i < 48; ++i) {
    Bytes b(static_cast<std::size_t>(16 + next_random() % 600));
    for (std::uint8_t& x : b) x = static_cast<std::uint8_t>(next_random());
    write_file(out / "roundtrip" / ("random_" + std::to_string(i)), b);
    ++counts[2];
  }

  // sql: [statement][types][from][to][level][joint][L][options][payload] (fuzz_sql.cc).
  const std::size_t option_count = sizeof(kOptions) / sizeof(kOptions[0]);
  for (int statement = 0; statement < 15; ++statement) {
    const bool bvh = statement == 0 || statement == 11 || statement == 13;
    for (int k = 0; k < 4; ++k) {
      const std::string options = bvh ? kOptions[next_random() % option_count] : "";
      Bytes seed = {static_cast<std::uint8_t>(statement),
                    static_cast<std::uint8_t>(k == 3 ? 8 : 0),
                    static_cast<std::uint8_t>(next_random() % 6),
                    0,
                    static_cast<std::uint8_t>(3 + next_random() % 20),
                    0,
                    static_cast<std::uint8_t>(next_random() % 3),
                    static_cast<std::uint8_t>(next_random() % 8),
                    static_cast<std::uint8_t>(options.size())};
      seed.insert(seed.end(), options.begin(), options.end());
      if (bvh) {
        const std::string& text = src[next_random() % src.size()].bvh;
        seed.insert(seed.end(), text.begin(), text.end());
      } else if (!streams.empty()) {
        const Bytes& s = streams[next_random() % streams.size()];
        seed.insert(seed.end(), s.begin(), s.end());
      }
      write_file(out / "sql" / ("statement" + std::to_string(statement) + "_" + std::to_string(k)), seed);
      ++counts[3];
    }
    // The static streams (every statement that decodes one) and the wide BVH (those that encode).
    const Bytes* payload = nullptr;
    std::string text;
    if (bvh && !wide.empty()) {
      text = wide[static_cast<std::size_t>(statement) % wide.size()].bvh;
    } else if (!bvh && !statics.empty()) {
      payload = &statics[static_cast<std::size_t>(statement) % statics.size()];
    }
    Bytes seed = {static_cast<std::uint8_t>(statement), 0x10, 0, 0, 0, 0, 3, 0, 0};  // to NULL, level 3
    if (payload) seed.insert(seed.end(), payload->begin(), payload->end());
    seed.insert(seed.end(), text.begin(), text.end());
    write_file(out / "sql" / ("statement" + std::to_string(statement) + "_hostile"), seed);
    ++counts[3];
  }

  // library: op lists (fuzz_library.cc), random and a few read-heavy ones.
  for (int i = 0; i < 32; ++i) {
    Bytes b(static_cast<std::size_t>(8 + next_random() % 120));
    for (std::uint8_t& x : b) x = static_cast<std::uint8_t>(next_random());
    write_file(out / "library" / ("random_" + std::to_string(i)), b);
    ++counts[4];
  }
  for (std::uint8_t table = 0; table < 4; ++table) {
    // corrupt one byte of row r, then read every clip at level 0 and the first rows by range.
    for (std::uint8_t r = 0; r < 6; ++r) {
      const Bytes b = {table, 0,
                       0,     static_cast<std::uint8_t>(r * 3),
                       0,     static_cast<std::uint8_t>(r * 17),
                       0,     0x55,
                       0,     4,
                       2,     0,
                       0,     0,
                       1,     0,
                       1,     5,
                       0,     4,
                       7};
      write_file(out / "library" / ("corrupt_" + std::to_string(table) + "_" + std::to_string(r)), b);
      ++counts[4];
    }
  }
  // library: rows swapped between two clips (op 8: all, headers, heads, chunk rows, a slot,
  // an index) or clip rows swapped (op 9: ids, facts, one fact), then checked reads (op 10)
  // of every column of both clips. Clips 0 and 7 are the twins (the same facts), 5 and 6
  // have chunk heads. Tables 4..7: the same without the digest column (no twin there). One
  // table per pair and way, in turn (each seed takes a while: 36 of them).
  const std::pair<std::uint8_t, std::uint8_t> pairs[] = {{0, 7}, {5, 6}, {1, 5}, {2, 3}};
  for (std::uint8_t p = 0; p < 4; ++p) {
    const auto [a, b] = pairs[p];
    for (std::uint8_t how = 0; how < 9; ++how) {
      const auto table = static_cast<std::uint8_t>((p + how) % 8);
      Bytes seed = {table, a};
      // op 8 takes a slot (how 4) or an index (how 5) more; op 9 a column (its how 2).
      if (how < 6) {
        seed.insert(seed.end(), {8, b, how});
        if (how >= 4) seed.push_back(how == 4 ? 31 : 0);
      } else {
        seed.insert(seed.end(), {9, b, static_cast<std::uint8_t>(how - 6)});
        if (how == 8) seed.push_back(6);  // the digest (a fact in tables without it)
      }
      for (std::uint8_t column = 0; column < 4; ++column) {
        for (std::uint8_t clip : {a, b}) {
          // a checked read of one clip (params bit 4); clip and trajectory at level 1 from frame 2
          // (bits 0, 1); the trajectory of 'Head_end'
          seed.insert(seed.end(), {clip, 10, column, static_cast<std::uint8_t>(16 | (column & 1 ? 3 : 0))});
          if (column & 1) seed.insert(seed.end(), {1, 2});
          if (column == 3) seed.push_back(3);
        }
      }
      write_file(out / "library" /
                     ("swap_" + std::to_string(table) + "_" + std::to_string(a) + "_" + std::to_string(b) + "_" +
                      std::to_string(how)),
                 seed);
      ++counts[4];
    }
  }
  std::cout << "fuzz_seeds: " << src.size() << " clips; seeds: bvh " << counts[0] << ", stream " << counts[1]
            << ", roundtrip " << counts[2] << ", sql " << counts[3] << ", library " << counts[4] << " in "
            << out.string() << " (" << use.seeded << " from the corpus)\n";
  if (!corpus_ok && in_ci) {
    std::cerr << "fuzz_seeds: CI is set and the corpus seeds are incomplete (above)\n";
    return 1;
  }
  return 0;
}
