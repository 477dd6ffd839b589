// The <table>_pose.data BLOB of pose_feature.h: pack_features, unpack_features.
#include <algorithm>
#include <cstdint>
#include <string>

#include "pose_feature.h"

namespace motion::sql::pose {
namespace {

constexpr int kMaxRice = 16;  // zigzag residuals are below 2^15 (|residual| <= 4 x kMaxValue)
constexpr int kRiceBits = 5;  // the bits of a block's Rice parameter
constexpr std::uint32_t kMaxQuotient = 1u << 16;
constexpr std::uint8_t kVersion = 2;
constexpr std::size_t kPrefixBytes = 1 + 2 * (kEffectors + 1) + 4;

// What a version fixes: frames per bit-packed block, units per coded step, the largest coded value.
struct Layout {
  int block;
  int step;
  int max_coded;
};
constexpr Layout kLayouts[] = {{32, 1, kMaxValue}, {64, kStoredStep, kMaxStored}};  // versions 1, 2

std::uint32_t zigzag(std::int32_t v) {
  return (static_cast<std::uint32_t>(v) << 1) ^ static_cast<std::uint32_t>(-(static_cast<std::int64_t>(v) < 0));
}
std::int32_t unzigzag(std::uint32_t u) {
  return static_cast<std::int32_t>(u >> 1) ^ -static_cast<std::int32_t>(u & 1u);
}

// The prediction of value i of frame f from the frames before it: the previous
// value (order 1), or the line through the two previous (order 2).
std::int32_t predict(const std::int16_t* q, int f, int i, int order) {
  auto v = [&](int g) {
    return std::int32_t{q[static_cast<std::size_t>(g) * kPositionValues + static_cast<std::size_t>(i)]};
  };
  if (f == 0) return 0;
  if (f == 1 || order == 1) return v(f - 1);
  return 2 * v(f - 1) - v(f - 2);
}

}  // namespace

std::vector<std::uint8_t> pack_features(const Features& f) {
  std::vector<std::uint8_t> out;
  out.push_back(kVersion);
  auto u16 = [&](int v) {
    out.push_back(static_cast<std::uint8_t>(v & 0xff));
    out.push_back(static_cast<std::uint8_t>((v >> 8) & 0xff));
  };
  u16(f.roles.root);
  for (int e : f.roles.effector) u16(e);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(static_cast<std::uint32_t>(f.frames) >> (8 * i)));
  std::uint64_t acc = 0;
  int bits = 0;
  auto put = [&](std::uint32_t v, int w) {
    acc |= std::uint64_t{v} << bits;
    bits += w;
    while (bits >= 8) {
      out.push_back(static_cast<std::uint8_t>(acc & 0xff));
      acc >>= 8;
      bits -= 8;
    }
  };
  const Layout& layout = kLayouts[kVersion - 1];
  const int block = layout.block;
  // The values in coded steps (compute_features' are multiples of kStoredStep).
  std::vector<std::int16_t> coded(f.q.size());
  for (std::size_t i = 0; i < f.q.size(); ++i) coded[i] = static_cast<std::int16_t>(f.q[i] / layout.step);
  std::vector<std::uint32_t> r(static_cast<std::size_t>(block));
  for (int first = 0; first < f.frames; first += block) {
    const int end = std::min(f.frames, first + block);
    for (int i = 0; i < kPositionValues; ++i) {
      // The predictor and Rice parameter of the block: those that code it in the fewest bits.
      int best_order = 2;
      int best_k = 0;
      std::uint64_t best_bits = UINT64_MAX;
      for (int order = 1; order <= 2; ++order) {
        for (int g = first; g < end; ++g) {
          r[static_cast<std::size_t>(g - first)] =
              zigzag(coded[static_cast<std::size_t>(g) * kPositionValues + static_cast<std::size_t>(i)] -
                     predict(coded.data(), g, i, order));
        }
        for (int k = 0; k <= kMaxRice; ++k) {
          std::uint64_t b = 0;
          for (int g = 0; g < end - first; ++g) {
            b += (r[static_cast<std::size_t>(g)] >> k) + 1 + static_cast<unsigned>(k);
          }
          if (b < best_bits) {
            best_bits = b;
            best_k = k;
            best_order = order;
          }
        }
      }
      for (int g = first; g < end; ++g) {
        r[static_cast<std::size_t>(g - first)] =
            zigzag(coded[static_cast<std::size_t>(g) * kPositionValues + static_cast<std::size_t>(i)] -
                   predict(coded.data(), g, i, best_order));
      }
      put(static_cast<std::uint32_t>(best_order - 1), 1);
      put(static_cast<std::uint32_t>(best_k), kRiceBits);
      for (int g = 0; g < end - first; ++g) {
        const std::uint32_t v = r[static_cast<std::size_t>(g)];
        for (std::uint32_t q = v >> best_k; q > 0; --q) put(1, 1);
        put(0, 1);
        put(v & ((1u << best_k) - 1), best_k);
      }
    }
  }
  if (bits > 0) out.push_back(static_cast<std::uint8_t>(acc & 0xff));
  return out;
}

StatusOr<Features> unpack_features(const std::uint8_t* data, std::size_t size, double frame_time) {
  auto corrupt = [](const std::string& what) {
    return Status(ErrorCode::kCorrupt, "its pose features are damaged: " + what);
  };
  if (size < kPrefixBytes || data[0] < 1 || data[0] > kVersion)
    return corrupt("not a pose feature BLOB of version 1 or 2");
  const Layout& layout = kLayouts[data[0] - 1];
  const int block = layout.block;
  auto u16 = [&](std::size_t at) { return static_cast<int>(data[at] | (data[at + 1] << 8)); };
  Features f;
  f.frame_time = frame_time;
  f.roles.root = u16(1);
  for (int e = 0; e < kEffectors; ++e)
    f.roles.effector[static_cast<std::size_t>(e)] = u16(3 + 2 * static_cast<std::size_t>(e));
  std::uint32_t frames = 0;
  for (int i = 0; i < 4; ++i) frames |= std::uint32_t{data[kPrefixBytes - 4 + static_cast<std::size_t>(i)]} << (8 * i);
  // Every value takes at least one bit: a frame count beyond that is damage.
  if (std::uint64_t{frames} * kPositionValues > (size - kPrefixBytes) * 8) {
    return corrupt("a frame count of " + std::to_string(frames) + " in a BLOB of " + std::to_string(size) + " bytes");
  }
  f.frames = static_cast<int>(frames);
  f.q.resize(static_cast<std::size_t>(frames) * kPositionValues);
  std::size_t at = kPrefixBytes;
  std::uint64_t acc = 0;
  int bits = 0;
  bool short_read = false;
  auto get = [&](int w) -> std::uint32_t {
    while (bits < w) {
      if (at >= size) {
        short_read = true;
        return 0;
      }
      acc |= std::uint64_t{data[at++]} << bits;
      bits += 8;
    }
    const auto v = static_cast<std::uint32_t>(acc & ((std::uint64_t{1} << w) - 1));
    acc >>= w;
    bits -= w;
    return v;
  };
  for (int first = 0; first < f.frames; first += block) {
    const int end = std::min(f.frames, first + block);
    for (int i = 0; i < kPositionValues; ++i) {
      const int order = 1 + static_cast<int>(get(1));
      const int k = static_cast<int>(get(kRiceBits));
      if (k > kMaxRice)
        return corrupt("a Rice parameter of " + std::to_string(k) + " at frame " + std::to_string(first));
      for (int g = first; g < end; ++g) {
        std::uint32_t q = 0;
        while (get(1) == 1 && !short_read) {
          if (++q > kMaxQuotient) return corrupt("a residual too large at frame " + std::to_string(g));
        }
        const std::uint32_t u = (q << k) | get(k);
        const std::int32_t v = predict(f.q.data(), g, i, order) + unzigzag(u);
        if (short_read) return corrupt("it ends inside frame " + std::to_string(g));
        if (v < -layout.max_coded || v > layout.max_coded) {
          return corrupt("value " + std::to_string(v) + " at frame " + std::to_string(g) + " is out of range");
        }
        f.q[static_cast<std::size_t>(g) * kPositionValues + static_cast<std::size_t>(i)] = static_cast<std::int16_t>(v);
      }
    }
  }
  // The last byte's unused bits are zero.
  if (bits > 0 && acc != 0) return corrupt("bits set after its last frame");
  if (at != size) return corrupt(std::to_string(size - at) + " bytes after its last frame");
  // Decoded in coded steps (the predictions too): to units.
  for (std::int16_t& v : f.q) v = static_cast<std::int16_t>(v * layout.step);
  return f;
}

int features_version(const std::uint8_t* data, std::size_t size) { return size > 0 ? data[0] : 0; }

}  // namespace motion::sql::pose
