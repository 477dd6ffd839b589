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

TEST(ResourceLimits, SkeletonClaimsAreCheckedAgainstTheirBytes) {
  // A stream whose skeleton section claims a raw size far beyond its zstd frame.
  const Clip clip = synth_clip(SynthStyle::kBandai, SynthAction::kKick, 10);
  std::vector<std::uint8_t> bytes = encoded(clip, CodecId::kSpblf, CodingMode::kLossless, 0);
  StatusOr<stream::StreamHeader> h = stream::parse_stream_header(bytes.data(), bytes.size());
  ASSERT_TRUE(h.ok());
  // Many nodes: each costs bytes in the raw skeleton, so the claim is bounded by the section's size.
  Skeleton big;
  for (int i = 0; i < 20000; ++i) {
    Node n;
    n.name = "j" + std::to_string(i);
    n.parent = i - 1;
    n.offset = Eigen::Vector3d(0, 1, 0);
    n.channels = {Channel::kZrotation};
    big.nodes.push_back(n);
  }
  big.finalize();
  stream::StreamHeader forged = *h;
  forged.skeleton = big;  // 20000 joints, one channel each: 20000 values per frame
  forged.params.clear();
  std::vector<std::vector<std::uint8_t>> chunks;
  for (const stream::ChunkEntry& c : h->chunks) {
    chunks.emplace_back(bytes.begin() + static_cast<std::ptrdiff_t>(c.offset),
                        bytes.begin() + static_cast<std::ptrdiff_t>(c.offset + c.size));
  }
  const std::vector<std::uint8_t> stream = stream::write_stream(forged, chunks);
  const std::size_t peak = peak_during([&] {
    StatusOr<Clip> back = decode_stream(stream.data(), stream.size());
    EXPECT_FALSE(back.ok());
  });
  // The skeleton itself is what the header holds (a few MB); no frames x 20000 values.
  EXPECT_LT(peak, 64 * kMiB);
}

// Peak heap use of a decode against the bytes of what it returns.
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
