// Corruption sweeps (docs/reliability.md, "Corruption"): for small synthetic
// streams of every codec and mode, every single-byte change and every
// truncation is given to every decode call of motion/codec.h. Each call must
// either refuse with a documented stream error whose message names an offset
// inside the bytes it was given ("stream offset N: ..."), or succeed with a
// result bit-identical to the undamaged stream's. Never different values
// reported as valid; crashes and out-of-bounds reads are for ASan to report
// (every truncated input is a buffer of exactly its length).
//
// Four sweeps per stream:
//   - changed: every header byte XOR each single bit and XOR 0xFF, every
//     chunk byte XOR 0x01 and 0x80, checksums as they are. The header and
//     every chunk are covered by CRC-32C, which detects every burst of up to
//     32 bits, so decode_stream must refuse all of them.
//   - truncated: every length 0 .. size - 1; decode_stream must refuse all.
//   - repaired: every chunk byte XOR 0x01 and 0x80, and every chunk cut to
//     each length 0 .. size - 1, then the chunk's size and CRC in the index
//     and the header CRC recomputed (with_chunk), so that the damage reaches
//     the chunk decoders and only the decoded-values checksum inside the chunk
//     (docs/format.md) stands between it and the caller (and, in lossy IKBP
//     chunks, the tip stream's own CRC). Here a decoder may legitimately
//     ignore a few bytes; see kCoderTail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "motion/codec.h"
#include "motion/synth.h"
#include "stream/byte_writer.h"
#include "stream/crc32c.h"
#include "stream/stream_header.h"
#include "test_support.h"

namespace {

using motion::Clip;
using motion::CodecId;
using motion::CodingMode;
using motion::ErrorCode;
using motion::Status;
using motion::StatusOr;

// The bytes of a chunk a decoder may ignore, so that changing one (behind
// repaired CRCs) still decodes to the undamaged values:
//   - the first byte of each range-coder stream: the encoder's cache byte,
//     always 0 (docs/format.md, 4), which the decoder skips;
//   - the last kCoderTail bytes of the chunk's coded data: the coder's flush
//     writes 5 bytes, of which the decoder needs only enough to settle its
//     last decision;
//   - trailing zero bytes: IBKF's padding (docs/format.md, 6b), ignored by
//     design.
// A progressive chunk whose segment is too short for its level holds no
// coefficients: its 5 coder bytes are all tail.
constexpr std::size_t kCoderTail = 5;

// `stream` with chunk `k`'s bytes replaced by `chunk`, and the index entry's
// size and CRC, the header size and the header CRC rewritten to match: a
// stream whose checksums all hold.
std::vector<std::uint8_t> with_chunk(const std::vector<std::uint8_t>& stream, const motion::stream::StreamHeader& h,
                                     std::size_t k, const std::vector<std::uint8_t>& chunk) {
  const auto index = [&](bool replaced) {
    motion::stream::ByteWriter w;
    for (std::size_t i = 0; i < h.chunks.size(); ++i) {
      const motion::stream::ChunkEntry& c = h.chunks[i];
      const bool r = replaced && i == k;
      w.varint(c.first_frame);
      w.varint(c.frames);
      w.u8(c.level);
      if (h.version >= 2) w.u8(static_cast<std::uint8_t>((c.coder << 4) | c.layer));  // the key (format version 2)
      w.varint(r ? chunk.size() : c.size);
      w.u32(r ? motion::stream::crc32c(chunk.data(), chunk.size()) : c.crc);
    }
    return w.take();
  };
  const std::size_t index_at = h.header_size - 4 - index(false).size();
  motion::stream::ByteWriter w;
  w.bytes(stream.data(), index_at);
  w.bytes(index(true));
  w.patch_u32(8, static_cast<std::uint32_t>(w.size() + 4));
  w.u32(motion::stream::crc32c(w.data().data(), w.size()));
  for (std::size_t i = 0; i < h.chunks.size(); ++i) {
    if (i == k) {
      w.bytes(chunk);
    } else {
      w.bytes(stream.data() + h.chunks[i].offset, h.chunks[i].size);
    }
  }
  return w.take();
}

// ---- Results as bytes, so that "bit-identical" is one comparison. ----------

void put(std::string* s, const void* p, std::size_t n) { s->append(static_cast<const char*>(p), n); }
template <typename T>
void put_value(std::string* s, T v) {
  put(s, &v, sizeof v);
}

void put_skeleton(std::string* s, const motion::Skeleton& sk) {
  put_value(s, sk.node_count());
  for (const motion::Node& n : sk.nodes) {
    put_value(s, n.name.size());
    s->append(n.name);
    put_value(s, n.parent);
    put_value(s, n.is_end_site);
    put(s, n.offset.data(), 3 * sizeof(double));
    put_value(s, n.channels.size());
    for (motion::Channel c : n.channels) put_value(s, c);
  }
}

std::string clip_bytes(const Clip& c) {
  std::string s;
  put_skeleton(&s, c.skeleton);
  put_value(&s, c.frame_time);
  put_value(&s, c.frames);
  put_value(&s, c.position_rule);
  put(&s, c.values.data(), c.values.size() * sizeof(double));
  return s;
}

std::string info_bytes(const motion::StreamInfo& i) {
  std::string s;
  put_value(&s, i.codec);
  put_value(&s, i.mode);
  put_value(&s, i.frames);
  put_value(&s, i.frame_time);
  put_value(&s, i.segment_frames);
  put_value(&s, i.segments);
  put_value(&s, i.bytes);
  put_value(&s, i.header_bytes);
  for (double v : {i.step, i.max_error, i.shell, i.lambda}) put_value(&s, v);
  put_value(&s, i.levels);
  for (std::size_t b : i.level_bytes) put_value(&s, b);
  for (const motion::ChunkInfo& c : i.chunks) {
    for (std::size_t v : {static_cast<std::size_t>(c.first_frame), static_cast<std::size_t>(c.frames),
                          static_cast<std::size_t>(c.level), c.offset, c.size}) {
      put_value(&s, v);
    }
  }
  put_value(&s, i.position_rule);
  put_skeleton(&s, i.skeleton);
  return s;
}

std::string points_bytes(const std::vector<Eigen::Vector3d>& p) {
  std::string s;
  for (const Eigen::Vector3d& v : p) put(&s, v.data(), 3 * sizeof(double));
  return s;
}

// One call's outcome: a status, and when ok the result as bytes. `extent` is
// the size of the bytes the failing call was given (a preview's own size when
// it is the preview that fails to decode).
struct Outcome {
  Status status;
  std::string value;
  std::size_t extent = 0;
};

template <typename T>
Outcome outcome(const StatusOr<T>& r, std::size_t extent, const std::function<std::string(const T&)>& bytes) {
  Outcome o;
  o.extent = extent;
  o.status = r.status();
  if (r.ok()) o.value = bytes(*r);
  return o;
}

struct Call {
  std::string name;
  std::function<Outcome(const std::uint8_t*, std::size_t)> run;
  bool repaired = true;  // also run in the repaired sweeps (calls_for)
};

// ---- The streams under test. ------------------------------------------------

struct StreamCase {
  std::string name;
  Clip clip;
  motion::EncodeOptions options;
  bool padded = false;  // an IBKF chunk that ends in padding
};

// 10 frames in segments of 4: two full segments and a short one, which in
// the progressive codecs (2 levels) has a transform of 1 level only.
constexpr int kFrames = 10;
constexpr int kSegment = 4;

motion::EncodeOptions options(CodecId codec, CodingMode mode, double step_or_bound) {
  motion::EncodeOptions o;
  o.codec = codec;
  o.mode = mode;
  if (mode == CodingMode::kStep) o.step = step_or_bound;
  if (mode == CodingMode::kMaxError) o.max_error = step_or_bound;
  o.segment = kSegment;
  return o;
}

std::vector<StreamCase> stream_cases() {
  using motion::SynthAction;
  using motion::SynthStyle;
  const Clip walk = motion::synth_clip(SynthStyle::kCmu, SynthAction::kWalk, kFrames);
  const Clip cmu_dance = motion::synth_clip(SynthStyle::kCmu, SynthAction::kDance, kFrames);
  const Clip bandai_walk = motion::synth_clip(SynthStyle::kBandai, SynthAction::kWalk, kFrames);
  const Clip dance = motion::synth_clip(SynthStyle::kBandai, SynthAction::kDance, kFrames);
  std::vector<StreamCase> out;
  out.push_back({"spblf_lossless", walk, options(CodecId::kSpblf, CodingMode::kLossless, 0)});
  out.push_back({"spblf_step", dance, options(CodecId::kSpblf, CodingMode::kStep, 0.5)});
  out.push_back({"ikbp_lossless", dance, options(CodecId::kIkbp, CodingMode::kLossless, 0)});
  out.push_back({"ikbp_step", walk, options(CodecId::kIkbp, CodingMode::kStep, 0.5)});
  out.push_back({"ikbp_max_error", bandai_walk, options(CodecId::kIkbp, CodingMode::kMaxError, 0.5)});
  StreamCase fk{"fkbc_step", walk, options(CodecId::kFkbc, CodingMode::kStep, 0.5)};
  fk.options.levels = 2;
  out.push_back(fk);
  StreamCase roi{"fkbc_max_error_roi", walk, options(CodecId::kFkbc, CodingMode::kMaxError, 0.5)};
  roi.options.levels = 2;
  roi.options.roi_joints = {"RightFoot"};
  roi.options.roi_frames = {{2, 5}};
  out.push_back(roi);
  out.push_back({"ibkf_step", cmu_dance, options(CodecId::kIbkf, CodingMode::kStep, 0.5)});
  StreamCase dwt{"dwt_step", dance, options(CodecId::kDwt, CodingMode::kStep, 0.5)};
  dwt.options.levels = 2;
  out.push_back(dwt);
  // Format version 2: every wavelet chunk by coder 1 (docs/format.md 15).
  StreamCase fk_rans{"fkbc_step_rans", walk, options(CodecId::kFkbc, CodingMode::kStep, 0.5)};
  fk_rans.options.levels = 2;
  fk_rans.options.favour_speed = true;
  out.push_back(fk_rans);
  StreamCase dwt_rans{"dwt_step_rans", cmu_dance, options(CodecId::kDwt, CodingMode::kStep, 0.5)};
  dwt_rans.options.levels = 2;
  dwt_rans.options.favour_speed = true;
  out.push_back(dwt_rans);
  // Every lossless chunk by coder 1 (docs/format.md 15.4).
  StreamCase lossless_rans{"spblf_lossless_rans", dance, options(CodecId::kSpblf, CodingMode::kLossless, 0)};
  lossless_rans.options.favour_speed = true;
  out.push_back(lossless_rans);
  // IBKF pads a chunk whose values cost almost no bits (docs/format.md, 6b):
  // the walk's root alone (6 channels), standing still for 13312 frames: the
  // one segment has keys at both ends only, 12 bytes of coded data, and the
  // encoder pads it to 20 bytes (13312 x 6 <= 65536 + 728 x 20).
  const Clip first = motion::synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 1);
  Clip still;
  still.skeleton.nodes.push_back(first.skeleton.nodes[0]);
  still.skeleton.nodes[0].children.clear();
  still.skeleton.finalize();
  still.frame_time = first.frame_time;
  still.position_rule = first.position_rule;
  still.frames = 13312;
  const std::size_t channels = static_cast<std::size_t>(still.channel_count());
  for (int f = 0; f < still.frames; ++f)
    still.values.insert(still.values.end(), first.values.begin(),
                        first.values.begin() + static_cast<std::ptrdiff_t>(channels));
  StreamCase pad{"ibkf_step_padded", still, options(CodecId::kIbkf, CodingMode::kStep, 0.5)};
  pad.options.segment = still.frames;
  pad.padded = true;
  out.push_back(pad);
  return out;
}

// The first end effector's tip (docs/format.md, 6): its End Site with a
// non-zero OFFSET, else the end effector itself.
int tip_node(const motion::Skeleton& sk) {
  const std::vector<int> effectors = sk.end_effectors();
  if (effectors.empty()) return 0;
  const int effector = effectors.front();
  for (int child : sk.nodes[static_cast<std::size_t>(effector)].children) {
    if (sk.nodes[static_cast<std::size_t>(child)].is_end_site &&
        sk.nodes[static_cast<std::size_t>(child)].offset.norm() > 0) {
      return child;
    }
  }
  return effector;
}

// Every decode call of motion/codec.h that applies to the stream, with
// arguments that leave some chunks unread (so that a damaged chunk elsewhere
// is legitimately not noticed).
//
// The repaired sweeps run only the calls that decode chunks along a path of
// their own: decode_stream, the range, the progressive level decodes and
// previews, the tip's trajectory (IKBP reads it from the chunk heads) and
// chunk_head_sizes. The rest, left out there, either read the header alone
// (its bytes differ only in CRCs and chunk sizes) or decode through the same
// chunk decoder as decode_stream and then keep rows (a non-progressive level
// or preview, a root's trajectory).
std::vector<Call> calls_for(const motion::StreamInfo& info) {
  std::vector<Call> calls;
  const auto add = [&calls](std::string name, bool repaired,
                            std::function<Outcome(const std::uint8_t*, std::size_t)> run) {
    calls.push_back({std::move(name), std::move(run), repaired});
  };
  const int frames = info.frames;
  const int seg = info.segment_frames;
  const bool progressive = info.levels > 0;
  add("read_stream_info", false, [](const std::uint8_t* d, std::size_t n) {
    return outcome<motion::StreamInfo>(motion::read_stream_info(d, n), n, info_bytes);
  });
  add("decode_stream", true,
      [](const std::uint8_t* d, std::size_t n) { return outcome<Clip>(motion::decode_stream(d, n), n, clip_bytes); });
  // Across the first segment boundary.
  const int from = std::max(0, std::min(seg, frames) - 3);
  const int to = std::min(frames - 1, from + 5);
  add("decode_stream_range", true, [from, to](const std::uint8_t* d, std::size_t n) {
    return outcome<Clip>(motion::decode_stream_range(d, n, from, to), n, clip_bytes);
  });
  const int top = std::min(motion::max_preview_level(info), progressive ? info.levels : 1);
  for (int level = 1; level <= top; ++level) {
    add("decode_stream_level " + std::to_string(level), progressive,
        [level, frames](const std::uint8_t* d, std::size_t n) {
          return outcome<Clip>(motion::decode_stream_level(d, n, level, 0, frames - 1), n, clip_bytes);
        });
  }
  if (progressive) {
    add("decode_stream_level 1 range", false, [from, to](const std::uint8_t* d, std::size_t n) {
      return outcome<Clip>(motion::decode_stream_level(d, n, 1, from, to), n, clip_bytes);
    });
  }
  // A root (forward kinematics) and an end effector's tip, within the second
  // segment (a trajectory decodes one segment).
  const motion::Skeleton& sk = info.skeleton;
  const int tip = tip_node(sk);
  const int first = std::min(seg, frames - 1);
  const int last = std::min(2 * seg - 1, frames - 1);
  for (int node : tip != 0 ? std::vector<int>{0, tip} : std::vector<int>{0}) {
    const std::string name = sk.nodes[static_cast<std::size_t>(node)].name;
    add("decode_trajectory " + name, node == tip, [node, first, last](const std::uint8_t* d, std::size_t n) {
      return outcome<std::vector<Eigen::Vector3d>>(motion::decode_trajectory(d, n, node, first, last), n, points_bytes);
    });
    add("trajectory_reads " + name, false, [node, first, last](const std::uint8_t* d, std::size_t n) {
      return outcome<motion::TrajectoryReads>(motion::trajectory_reads(d, n, node, first, last), n,
                                              [](const motion::TrajectoryReads& r) {
                                                std::string s;
                                                for (int c : r.chunks) put_value(&s, c);
                                                put_value(&s, r.heads_only);
                                                return s;
                                              });
    });
  }
  add("chunk_head_sizes", true, [](const std::uint8_t* d, std::size_t n) {
    return outcome<std::vector<std::size_t>>(motion::chunk_head_sizes(d, n), n, [](const std::vector<std::size_t>& v) {
      std::string s;
      for (std::size_t x : v) put_value(&s, x);
      return s;
    });
  });
  // A preview is judged by what it decodes to (a progressive preview copies
  // chunks without decoding them, so a damaged one is found when it is read).
  add("preview_stream 1", progressive, [](const std::uint8_t* d, std::size_t n) {
    StatusOr<std::vector<std::uint8_t>> p = motion::preview_stream(d, n, 1);
    if (!p.ok()) return outcome<Clip>(p.status(), n, clip_bytes);
    return outcome<Clip>(motion::decode_stream(p->data(), p->size()), p->size(), clip_bytes);
  });
  return calls;
}

// ---- Checks. ----------------------------------------------------------------

// A refusal with a documented stream code, naming an offset within `extent`.
::testing::AssertionResult is_stream_error(const Status& s, std::size_t extent) {
  switch (s.code()) {
    case ErrorCode::kBadMagic:
    case ErrorCode::kBadVersion:
    case ErrorCode::kTruncated:
    case ErrorCode::kChecksum:
    case ErrorCode::kCorrupt: break;
    default:
      return ::testing::AssertionFailure() << "code " << static_cast<int>(s.code()) << " (" << s.message() << ")";
  }
  const std::string& m = s.message();
  const std::string prefix = "stream offset ";
  if (m.compare(0, prefix.size(), prefix) != 0) return ::testing::AssertionFailure() << "no offset: " << m;
  std::size_t i = prefix.size();
  std::size_t offset = 0;
  const std::size_t digits = i;
  while (i < m.size() && m[i] >= '0' && m[i] <= '9') offset = offset * 10 + static_cast<std::size_t>(m[i++] - '0');
  if (i == digits || m.compare(i, 2, ": ") != 0 || m.size() == i + 2) {
    return ::testing::AssertionFailure() << "malformed: " << m;
  }
  if (offset > extent) return ::testing::AssertionFailure() << "offset beyond the " << extent << " bytes: " << m;
  return ::testing::AssertionSuccess();
}

// Per call: how often it succeeded (with the undamaged result) in a sweep.
using Successes = std::map<std::string, int>;

class Sweeper {
 public:
  Sweeper(const std::string& name, const std::vector<std::uint8_t>& stream) : name_(name) {
    StatusOr<motion::StreamInfo> info = motion::read_stream_info(stream.data(), stream.size());
    EXPECT_TRUE(info.ok()) << info.status().message();
    if (!info.ok()) return;
    info_ = *info;
    calls_ = calls_for(info_);
    for (const Call& c : calls_) {
      Outcome o = c.run(stream.data(), stream.size());
      EXPECT_TRUE(o.status.ok()) << name << " " << c.name << ": " << o.status.message();
      baseline_.push_back(o.value);
    }
  }

  const motion::StreamInfo& info() const { return info_; }

  // Runs the calls on `data` and reports a broken promise (once per call and
  // sweep, with `what` naming the damage); `repaired`: only those marked for
  // the repaired sweeps.
  void check(const std::uint8_t* data, std::size_t size, const std::string& what, Successes* ok,
             bool repaired = false) {
    for (std::size_t k = 0; k < calls_.size(); ++k) {
      if (repaired && !calls_[k].repaired) continue;
      const Outcome o = calls_[k].run(data, size);
      if (o.status.ok()) {
        if (o.value == baseline_[k]) {
          ++(*ok)[calls_[k].name];
          continue;
        }
        if (reported_.insert(calls_[k].name + what.substr(0, what.find(' '))).second) {
          ADD_FAILURE() << name_ << ", " << what << ": " << calls_[k].name << " succeeded with a different result";
        }
        continue;
      }
      const ::testing::AssertionResult r = is_stream_error(o.status, o.extent);
      if (!r) {
        if (reported_.insert(calls_[k].name + what.substr(0, what.find(' ')) + "error").second) {
          ADD_FAILURE() << name_ << ", " << what << ": " << calls_[k].name << ": " << r.message();
        }
      }
    }
  }

 private:
  std::string name_;
  motion::StreamInfo info_;
  std::vector<Call> calls_;
  std::vector<std::string> baseline_;
  std::set<std::string> reported_;
};

// ---- The sweeps. ------------------------------------------------------------

class Corruption : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    for (StreamCase& c : stream_cases()) {
      if (c.name == GetParam()) case_ = std::move(c);
    }
    ASSERT_EQ(case_.name, GetParam());
    stream_ = motion_test::encode_ok(case_.clip, case_.options);
    ASSERT_FALSE(stream_.empty());
    sweeper_ = std::make_unique<Sweeper>(case_.name, stream_);
    const motion::StreamInfo& info = sweeper_->info();
    // The stream is what the case says: the codec and mode asked for (a
    // max-error encode that fell back to lossless would test something else).
    ASSERT_EQ(info.codec, case_.options.codec);
    ASSERT_EQ(info.mode, case_.options.mode);
    ASSERT_EQ(info.levels, std::max(case_.options.levels, 0) * (info.mode == CodingMode::kLossless ? 0 : 1));
    ASSERT_GE(info.chunks.size(), case_.padded ? 1u : 3u);
    if (case_.options.favour_speed) {  // the sweeps reach coder-1 chunks
      ASSERT_EQ(info.format_version, 2);
      ASSERT_TRUE(
          std::any_of(info.chunks.begin(), info.chunks.end(), [](const motion::ChunkInfo& c) { return c.coder == 1; }));
    }
    StatusOr<motion::stream::StreamHeader> h = motion::stream::parse_stream_header(stream_.data(), stream_.size());
    ASSERT_TRUE(h.ok()) << h.status().message();
    header_ = *h;
    for (std::size_t k = 0; k < info.chunks.size(); ++k) ASSERT_EQ(with_chunk(stream_, header_, k, chunk(k)), stream_);
    // A lossy IKBP stream's tip is read from the chunk heads: the sweeps cover that path.
    if (info.codec == CodecId::kIkbp && info.mode != CodingMode::kLossless) {
      const int tip = tip_node(info.skeleton);
      StatusOr<motion::TrajectoryReads> reads =
          motion::trajectory_reads(stream_.data(), stream_.size(), tip, info.segment_frames, info.segment_frames);
      ASSERT_TRUE(reads.ok()) << reads.status().message();
      ASSERT_TRUE(reads->heads_only) << info.skeleton.nodes[static_cast<std::size_t>(tip)].name << " is not a tip";
    }
  }

  std::vector<std::uint8_t> chunk(std::size_t k) const {
    const motion::ChunkInfo& c = sweeper_->info().chunks[k];
    return std::vector<std::uint8_t>(stream_.begin() + static_cast<std::ptrdiff_t>(c.offset),
                                     stream_.begin() + static_cast<std::ptrdiff_t>(c.offset + c.size));
  }

  // The last bytes of chunk k a decoder may ignore: the coder's flush and any
  // trailing zeros (kCoderTail).
  std::size_t tail(std::size_t k, std::size_t* zeros) const {
    const motion::ChunkInfo& c = sweeper_->info().chunks[k];
    *zeros = 0;
    while (*zeros < c.size && stream_[c.offset + c.size - 1 - *zeros] == 0) ++*zeros;
    return std::min<std::size_t>(c.size, *zeros + kCoderTail);
  }

  StreamCase case_;
  std::vector<std::uint8_t> stream_;
  motion::stream::StreamHeader header_;
  std::unique_ptr<Sweeper> sweeper_;
};

// Single-byte changes, checksums untouched: every one is refused by
// decode_stream, every one in the header also by read_stream_info; calls that
// do not read the damaged bytes return the undamaged result.
TEST_P(Corruption, EveryByteChanged) {
  const std::size_t n = stream_.size();
  const std::size_t header = sweeper_->info().header_bytes;
  // Every bit of the header; in the chunks, where the change only has to meet
  // the chunk's CRC and each value costs a decode of the chunks left intact,
  // the lowest and the highest bit.
  const std::vector<std::uint8_t> header_changes = {0x01, 0x02, 0x04, 0x08, 0x10, 0x20, 0x40, 0x80, 0xFF};
  const std::vector<std::uint8_t> chunk_changes = {0x01, 0x80};
  std::vector<std::uint8_t> damaged = stream_;
  Successes ok;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint8_t x : i < header ? header_changes : chunk_changes) {
      damaged[i] = static_cast<std::uint8_t>(stream_[i] ^ x);
      sweeper_->check(damaged.data(), n, "byte " + std::to_string(i) + " ^ " + std::to_string(x), &ok);
    }
    damaged[i] = stream_[i];
  }
  EXPECT_EQ(ok["decode_stream"], 0);
  EXPECT_EQ(ok["read_stream_info"], static_cast<int>((n - header) * chunk_changes.size()));
}

// Every truncation: decode_stream refuses each; read_stream_info succeeds
// exactly when the header is whole.
TEST_P(Corruption, EveryTruncation) {
  const std::size_t n = stream_.size();
  const std::size_t header = sweeper_->info().header_bytes;
  Successes ok;
  for (std::size_t len = 0; len < n; ++len) {
    // A buffer of exactly `len` bytes, so that ASan sees any read past it.
    const std::vector<std::uint8_t> cut(stream_.begin(), stream_.begin() + static_cast<std::ptrdiff_t>(len));
    sweeper_->check(cut.data(), len, "length " + std::to_string(len), &ok);
  }
  EXPECT_EQ(ok["decode_stream"], 0);
  EXPECT_EQ(ok["read_stream_info"], static_cast<int>(n - header));
}

// Chunk bytes changed behind repaired CRCs: only the chunk decoders and the
// decoded-values checksum stand in the way. decode_stream may succeed only
// with the undamaged values, and only for the few bytes a decoder ignores.
TEST_P(Corruption, EveryChunkByteChangedBehindRepairedChecksums) {
  const motion::StreamInfo& info = sweeper_->info();
  const std::uint8_t changes[] = {0x01, 0x80};
  const bool two_coders = info.codec == CodecId::kIkbp && info.mode != CodingMode::kLossless;
  Successes ok;
  std::size_t padding_seen = 0;
  for (std::size_t k = 0; k < info.chunks.size(); ++k) {
    const motion::ChunkInfo& c = info.chunks[k];
    std::set<std::size_t> ignored;  // positions within the chunk
    for (std::size_t i = 0; i < c.size; ++i) {
      for (std::uint8_t x : changes) {
        std::vector<std::uint8_t> bytes = chunk(k);
        bytes[i] ^= x;
        const std::vector<std::uint8_t> damaged = with_chunk(stream_, header_, k, bytes);
        const int before = ok["decode_stream"];
        sweeper_->check(damaged.data(), damaged.size(),
                        "chunk " + std::to_string(k) + " byte " + std::to_string(i) + " ^ " + std::to_string(x), &ok,
                        true);
        if (ok["decode_stream"] != before) ignored.insert(i);
      }
    }
    // Outside the tail (the flush and any trailing zeros), at most one byte
    // per coder stream, and a byte that is 0 in the stream (a cache byte).
    std::size_t zeros = 0;
    const std::size_t tail = this->tail(k, &zeros);
    std::size_t heads = 0;
    bool heads_zero = true;
    std::string at;
    for (std::size_t i : ignored) {
      at += " " + std::to_string(i);
      if (i >= c.size - tail) continue;
      ++heads;
      heads_zero = heads_zero && stream_[c.offset + i] == 0;
    }
    EXPECT_TRUE(heads <= (two_coders ? 2u : 1u) && heads_zero)
        << case_.name << " chunk " << k << " (level " << c.level << ", " << c.size << " bytes, " << zeros
        << " trailing zeros) ignores bytes" << at;
    if (case_.padded) padding_seen += zeros;
  }
  if (case_.padded) {
    EXPECT_GE(padding_seen, 4u) << "the padded chunk has no padding";
  }
}

// Every chunk cut short behind repaired CRCs: the decoders find the end of
// their data. decode_stream may succeed (with the undamaged values) only when
// the cut leaves out nothing but the chunk's tail.
TEST_P(Corruption, EveryChunkTruncatedBehindRepairedChecksums) {
  const motion::StreamInfo& info = sweeper_->info();
  Successes ok;
  for (std::size_t k = 0; k < info.chunks.size(); ++k) {
    const std::vector<std::uint8_t> whole = chunk(k);
    std::size_t zeros = 0;
    const std::size_t tail = this->tail(k, &zeros);
    std::size_t shortest = whole.size();  // the shortest cut that still decodes
    for (std::size_t len = 0; len < whole.size(); ++len) {
      const std::vector<std::uint8_t> cut(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(len));
      const std::vector<std::uint8_t> damaged = with_chunk(stream_, header_, k, cut);
      const int before = ok["decode_stream"];
      sweeper_->check(damaged.data(), damaged.size(), "chunk " + std::to_string(k) + " cut to " + std::to_string(len),
                      &ok, true);
      if (ok["decode_stream"] != before) shortest = std::min(shortest, len);
    }
    EXPECT_GE(shortest, whole.size() - tail) << case_.name << " chunk " << k << " (" << whole.size() << " bytes, "
                                             << zeros << " trailing zeros) decodes when cut to " << shortest;
  }
}

// The judge itself: what counts as a stream error.
TEST(CorruptionHarness, StreamErrorsNameAnOffsetWithinTheInput) {
  EXPECT_TRUE(is_stream_error(Status(ErrorCode::kChecksum, "stream offset 10: checksum mismatch"), 10));
  EXPECT_TRUE(is_stream_error(Status(ErrorCode::kTruncated, "stream offset 0: truncated"), 0));
  EXPECT_FALSE(is_stream_error(Status(ErrorCode::kChecksum, "stream offset 11: checksum mismatch"), 10));
  EXPECT_FALSE(is_stream_error(Status(ErrorCode::kCorrupt, "SPBLF parameters: channel count"), 10));
  EXPECT_FALSE(is_stream_error(Status(ErrorCode::kCorrupt, "stream offset : x"), 10));
  EXPECT_FALSE(is_stream_error(Status(ErrorCode::kCorrupt, "stream offset 3:"), 10));
  EXPECT_FALSE(is_stream_error(Status(ErrorCode::kInvalidArgument, "stream offset 3: x"), 10));
  EXPECT_FALSE(is_stream_error(Status(), 10));
}

std::vector<std::string> case_names() {
  std::vector<std::string> names;
  for (const StreamCase& c : stream_cases()) names.push_back(c.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Streams, Corruption, ::testing::ValuesIn(case_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
