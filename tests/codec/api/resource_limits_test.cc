// Resource limits (issue 6, section 5; docs/reliability.md): inputs that claim
// 2^31 frames or huge skeletons are refused before anything of that size is
// allocated, and a decode's peak heap use is a small multiple of its output.
// The replaced global operator new / delete below count the live bytes of
// this program and their peak.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "motion/bvh.h"
#include "motion/codec.h"
#include "motion/synth.h"
#include "stream/stream_header.h"

namespace {

std::atomic<std::size_t> g_live{0};
std::atomic<std::size_t> g_peak{0};

void* counted_alloc(std::size_t n) {
  // A size header in front of each block, so that delete knows what it frees.
  constexpr std::size_t kHeader = alignof(std::max_align_t);
  if (n > SIZE_MAX - kHeader) throw std::bad_alloc();
  auto* p = static_cast<unsigned char*>(std::malloc(n + kHeader));
  if (p == nullptr) throw std::bad_alloc();
  *reinterpret_cast<std::size_t*>(p) = n;
  const std::size_t live = g_live.fetch_add(n) + n;
  std::size_t peak = g_peak.load();
  while (live > peak && !g_peak.compare_exchange_weak(peak, live)) {
  }
  return p + kHeader;
}

void counted_free(void* q) noexcept {
  if (q == nullptr) return;
  auto* p = static_cast<unsigned char*>(q) - alignof(std::max_align_t);
  g_live.fetch_sub(*reinterpret_cast<std::size_t*>(p));
  std::free(p);
}

}  // namespace

void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void operator delete(void* p) noexcept { counted_free(p); }
void operator delete[](void* p) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_free(p); }

namespace motion {
namespace {

// The peak of live heap bytes above what was live before, while `f` runs.
template <typename F>
std::size_t peak_during(F&& f) {
  const std::size_t before = g_live.load();
  g_peak.store(before);
  f();
  return g_peak.load() - before;
}

constexpr std::size_t kMiB = std::size_t{1} << 20;

std::vector<std::uint8_t> encoded(const Clip& clip, CodecId codec, CodingMode mode, double value, int segment = 0) {
  EncodeOptions o;
  o.codec = codec;
  o.mode = mode;
  o.step = value;
  o.max_error = value;
  if (segment > 0) o.segment = segment;
  StatusOr<std::vector<std::uint8_t>> bytes = encode_clip(clip, o);
  EXPECT_TRUE(bytes.ok()) << bytes.status().message();
  return bytes.ok() ? *bytes : std::vector<std::uint8_t>();
}

// A valid stream re-written so that its header claims `frames` frames, all in
// its first chunk (CRCs correct): only the counts are lies.
std::vector<std::uint8_t> claiming_frames(const std::vector<std::uint8_t>& bytes, std::uint32_t frames) {
  StatusOr<stream::StreamHeader> h = stream::parse_stream_header(bytes.data(), bytes.size());
  EXPECT_TRUE(h.ok());
  if (!h.ok()) return {};
  stream::StreamHeader forged = *h;
  const stream::ChunkEntry first = forged.chunks.front();
  std::vector<std::uint8_t> chunk(bytes.begin() + static_cast<std::ptrdiff_t>(first.offset),
                                  bytes.begin() + static_cast<std::ptrdiff_t>(first.offset + first.size));
  forged.frames = frames;
  forged.segment_frames = frames;
  forged.chunks.assign(1, first);
  forged.chunks[0].frames = frames;
  return stream::write_stream(forged, {chunk});
}

TEST(ResourceLimits, StreamsClaimingTwoToThe31FramesAreRefusedCheaply) {
  const Clip clip = synth_clip(SynthStyle::kCmu, SynthAction::kWalk, 40);
  const struct {
    CodecId codec;
    CodingMode mode;
  } kCases[] = {{CodecId::kSpblf, CodingMode::kLossless},
                {CodecId::kSpblf, CodingMode::kStep},
                {CodecId::kIkbp, CodingMode::kStep},
                {CodecId::kIbkf, CodingMode::kStep}};
  for (const auto& c : kCases) {
    const std::vector<std::uint8_t> forged = claiming_frames(encoded(clip, c.codec, c.mode, 0.5), 0x7fffffffu);
    ASSERT_FALSE(forged.empty());
    std::string message;
    const std::size_t peak = peak_during([&] {
      StatusOr<Clip> back = decode_stream(forged.data(), forged.size());
      ASSERT_FALSE(back.ok()) << codec_name(c.codec);
      message = back.status().message();
      StatusOr<Clip> range = decode_stream_range(forged.data(), forged.size(), 0x7ffffff0, 0x7ffffffe);
      ASSERT_FALSE(range.ok());
      StatusOr<std::vector<Eigen::Vector3d>> t = decode_trajectory(forged.data(), forged.size(), 5, 0, 0x7ffffffe);
      ASSERT_FALSE(t.ok());
    });
    EXPECT_NE(message.find("stream offset"), std::string::npos) << message;
    EXPECT_LT(peak, 4 * kMiB) << codec_name(c.codec) << ": " << message;
  }
}

TEST(ResourceLimits, BvhClaimingHugeFrameCountsIsRefusedCheaply) {
  const std::string header =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
      "Yrotation\n"
      "  End Site\n  {\n    OFFSET 0 10 0\n  }\n}\nMOTION\n";
  for (const char* frames : {"2147483647", "2147483648", "100000000", "99999999999999999999"}) {
    const std::string text = header + "Frames: " + frames + "\nFrame Time: 0.033333\n1 2 3 4 5 6\n1 2 3 4 5 6\n";
    std::string message;
    const std::size_t peak = peak_during([&] {
      StatusOr<Clip> clip = parse_bvh(text, "claims.bvh");
      ASSERT_FALSE(clip.ok()) << frames;
      message = clip.status().message();
    });
    EXPECT_NE(message.find("claims.bvh:"), std::string::npos) << message;
    EXPECT_LT(peak, kMiB) << frames << ": " << message;
  }
}

// --- hand-forged headers (docs/format.md), independent of the stream writer ---

// CRC-32C as docs/format.md section 0 defines it (reflected 0x82F63B78, init and final XOR 0xFFFFFFFF).
std::uint32_t doc_crc32c(const std::uint8_t* p, std::size_t n) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0x82F63B78u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

std::uint64_t read_varint(const std::vector<std::uint8_t>& b, std::size_t* pos) {
  std::uint64_t v = 0;
  for (int shift = 0;; shift += 7) {
    const std::uint8_t byte = b.at((*pos)++);
    v |= std::uint64_t{byte & 0x7Fu} << shift;
    if (!(byte & 0x80u)) return v;
  }
}

void put_varint(std::vector<std::uint8_t>* out, std::uint64_t v) {
  do {
    out->push_back(static_cast<std::uint8_t>((v & 0x7Fu) | (v >= 0x80 ? 0x80u : 0u)));
    v >>= 7;
  } while (v != 0);
}

struct SkeletonForgery {
  std::vector<std::uint8_t> bytes;
  std::size_t raw_size_offset = 0;  // where the skeleton section's varint R starts
  std::size_t zstd_offset = 0;      // where its zstd frame starts
  std::uint64_t true_raw_size = 0;
};

// `bytes` with the skeleton section's uncompressed size R (docs/format.md
// section 3) replaced by `claim`: the section size S, the header size H and the
// header CRC rewritten to match, the zstd frame and everything else untouched.
SkeletonForgery claiming_raw_size(const std::vector<std::uint8_t>& bytes, std::uint64_t claim) {
  SkeletonForgery out;
  const std::uint32_t h = static_cast<std::uint32_t>(bytes[8]) | static_cast<std::uint32_t>(bytes[9]) << 8 |
                          static_cast<std::uint32_t>(bytes[10]) << 16 | static_cast<std::uint32_t>(bytes[11]) << 24;
  std::size_t pos = 12 + 2 + 4 * 8;  // mode, position rule, step, max_error, shell, lambda
  read_varint(bytes, &pos);          // frames
  pos += 8;                          // frame_time
  read_varint(bytes, &pos);          // segment_frames
  pos += 1;                          // levels
  const std::size_t s_offset = pos;
  const std::uint64_t section = read_varint(bytes, &pos);
  const std::size_t r_offset = pos;
  out.true_raw_size = read_varint(bytes, &pos);
  const std::size_t zstd = pos;
  const std::size_t section_end = r_offset + static_cast<std::size_t>(section);
  std::vector<std::uint8_t> r;
  put_varint(&r, claim);
  std::vector<std::uint8_t> f(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(s_offset));
  put_varint(&f, section - (zstd - r_offset) + r.size());
  out.raw_size_offset = f.size();
  f.insert(f.end(), r.begin(), r.end());
  out.zstd_offset = f.size();
  f.insert(f.end(), bytes.begin() + static_cast<std::ptrdiff_t>(zstd),
           bytes.begin() + static_cast<std::ptrdiff_t>(h - 4));
  const std::uint32_t new_h = static_cast<std::uint32_t>(f.size() + 4);
  for (int k = 0; k < 4; ++k) f[8 + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(new_h >> (8 * k));
  const std::uint32_t crc = doc_crc32c(f.data(), f.size());
  for (int k = 0; k < 4; ++k) f.push_back(static_cast<std::uint8_t>(crc >> (8 * k)));
  f.insert(f.end(), bytes.begin() + static_cast<std::ptrdiff_t>(h), bytes.end());
  EXPECT_LE(section_end, h - 4u);
  out.bytes = std::move(f);
  return out;
}

TEST(ResourceLimits, SkeletonClaimsAreCheckedAgainstTheirBytes) {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  ASSERT_EQ(doc_crc32c(check, sizeof check), 0xE3069283u) << "the test's CRC-32C is not the format's";
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kKick, 10);
  const std::vector<std::uint8_t> bytes = encoded(clip, CodecId::kSpblf, CodingMode::kLossless, 0);
  {
    // The forgery itself is sound: the true size, rewritten, decodes.
    const SkeletonForgery same = claiming_raw_size(bytes, claiming_raw_size(bytes, 1).true_raw_size);
    EXPECT_EQ(same.bytes, bytes);
    StatusOr<Clip> back = decode_stream(same.bytes.data(), same.bytes.size());
    ASSERT_TRUE(back.ok()) << back.status().message();
  }
  // 2^30 (the largest raw size allowed) from a frame of a few hundred bytes: the
  // ratio check (at most 64 x the compressed bytes + 65536) refuses it, naming R's offset.
  const std::uint64_t kMaxRaw = std::uint64_t{1} << 30;
  const SkeletonForgery huge = claiming_raw_size(bytes, kMaxRaw);
  std::string message;
  const std::size_t peak = peak_during([&] {
    StatusOr<Clip> back = decode_stream(huge.bytes.data(), huge.bytes.size());
    ASSERT_FALSE(back.ok());
    EXPECT_EQ(back.status().code(), ErrorCode::kCorrupt);
    message = back.status().message();
  });
  EXPECT_NE(message.find("stream offset " + std::to_string(huge.raw_size_offset) + ": the skeleton section claims " +
                         std::to_string(kMaxRaw) + " bytes"),
            std::string::npos)
      << message;
  EXPECT_LT(peak, kMiB) << message;
  // Within the ratio but not the zstd frame's declared size: the frame check, at the frame.
  const SkeletonForgery off = claiming_raw_size(bytes, huge.true_raw_size + 1);
  StatusOr<Clip> back = decode_stream(off.bytes.data(), off.bytes.size());
  ASSERT_FALSE(back.ok());
  EXPECT_EQ(back.status().code(), ErrorCode::kCorrupt);
  EXPECT_NE(back.status().message().find("stream offset " + std::to_string(off.zstd_offset) +
                                         ": the skeleton section is not a zstd frame of the declared size"),
            std::string::npos)
      << back.status().message();
  // Beyond 2^30: refused as a count, before the ratio is looked at.
  const SkeletonForgery over = claiming_raw_size(bytes, kMaxRaw + 1);
  back = decode_stream(over.bytes.data(), over.bytes.size());
  ASSERT_FALSE(back.ok());
  EXPECT_NE(back.status().message().find("stream offset " + std::to_string(over.raw_size_offset) + ": skeleton size " +
                                         std::to_string(kMaxRaw + 1) + " exceeds the limit"),
            std::string::npos)
      << back.status().message();
}

TEST(ResourceLimits, DecodingAllocatesASmallMultipleOfItsOutput) {
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kDance, 2000);
  const std::size_t output = clip.values.size() * sizeof(double);
  const struct {
    CodecId codec;
    CodingMode mode;
    double value;
  } kCases[] = {{CodecId::kSpblf, CodingMode::kLossless, 0}, {CodecId::kSpblf, CodingMode::kStep, 0.5},
                {CodecId::kIkbp, CodingMode::kStep, 0.5},    {CodecId::kFkbc, CodingMode::kStep, 0.5},
                {CodecId::kIbkf, CodingMode::kStep, 0.5},    {CodecId::kDwt, CodingMode::kStep, 0.5}};
  for (const auto& c : kCases) {
    const std::vector<std::uint8_t> bytes = encoded(clip, c.codec, c.mode, c.value);
    ASSERT_FALSE(bytes.empty());
    const std::size_t whole = peak_during([&] { ASSERT_TRUE(decode_stream(bytes.data(), bytes.size()).ok()); });
    // The output, plus at most twice its size in working memory (segment buffers, converted values) and 2 MiB.
    EXPECT_LE(whole, 3 * output + 2 * kMiB) << codec_name(c.codec) << " whole: " << whole << " for " << output;
    // A 10-frame range: the covering segments' worth, not the clip's.
    const std::size_t range =
        peak_during([&] { ASSERT_TRUE(decode_stream_range(bytes.data(), bytes.size(), 1000, 1009).ok()); });
    EXPECT_LE(range, output / 4 + 2 * kMiB) << codec_name(c.codec) << " range: " << range;
    std::printf("%s %s: whole decode peak %zu bytes for %zu output (%.2fx); 10-frame range %zu\n", codec_name(c.codec),
                mode_name(c.mode), whole, output, static_cast<double>(whole) / static_cast<double>(output), range);
  }
}

}  // namespace
}  // namespace motion
