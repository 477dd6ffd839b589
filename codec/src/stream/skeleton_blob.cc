#include "stream/skeleton_blob.h"

#include <zstd.h>

#include <cmath>

#include "stream/byte_reader.h"
#include "stream/byte_writer.h"

namespace motion::stream {
namespace {

constexpr std::uint64_t kMaxNodes = 100000;
constexpr std::size_t kMaxName = 4096;
// The serialised skeleton may not be larger than this (about 100x a 100000-node one).
constexpr std::uint64_t kMaxRawSize = std::uint64_t{1} << 30;

}  // namespace

std::vector<std::uint8_t> write_skeleton_blob(const Skeleton& sk) {
  ByteWriter w;
  w.varint(static_cast<std::uint64_t>(sk.node_count()));
  for (const Node& n : sk.nodes) {
    w.string(n.name);
    w.varint(static_cast<std::uint64_t>(n.parent + 1));
    w.u8(n.is_end_site ? 1 : 0);
    for (int i = 0; i < 3; ++i) w.f64(n.offset[i]);
    w.u8(static_cast<std::uint8_t>(n.channels.size()));
    for (Channel c : n.channels) w.u8(static_cast<std::uint8_t>(c));
  }
  const std::vector<std::uint8_t>& raw = w.data();
  std::vector<std::uint8_t> packed(ZSTD_compressBound(raw.size()));
  const std::size_t n = ZSTD_compress(packed.data(), packed.size(), raw.data(), raw.size(), 19);
  packed.resize(ZSTD_isError(n) ? 0 : n);
  ByteWriter out;
  out.varint(raw.size());
  out.bytes(packed);
  return out.take();
}

StatusOr<Skeleton> read_skeleton_blob(const std::uint8_t* data, std::size_t size, std::size_t base) {
  ByteReader head(data, size, base);
  const std::uint64_t raw_size = head.count(kMaxRawSize, "skeleton size");
  if (!head.ok()) return head.status();
  // A serialised skeleton compresses a few times at most: refuse claims far beyond (zstd RLE could expand much more).
  if (raw_size > 64 * std::uint64_t{head.remaining()} + 65536) {
    return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(base) + ": the skeleton section claims " +
                                           std::to_string(raw_size) + " bytes from " +
                                           std::to_string(head.remaining()));
  }
  const unsigned long long frame_size = ZSTD_getFrameContentSize(data + head.pos(), head.remaining());
  if (frame_size == ZSTD_CONTENTSIZE_ERROR || frame_size != raw_size) {
    return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(base + head.pos()) +
                                           ": the skeleton section is not a zstd frame of the declared size");
  }
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(raw_size));
  const std::size_t got = ZSTD_decompress(raw.data(), raw.size(), data + head.pos(), head.remaining());
  if (ZSTD_isError(got) || got != raw.size()) {
    return Status(ErrorCode::kCorrupt,
                  "stream offset " + std::to_string(base + head.pos()) + ": the skeleton section does not decompress");
  }
  ByteReader r(raw.data(), raw.size(), 0);
  auto fail = [&](const std::string& what) {
    return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(base) + ": skeleton: " + what);
  };
  Skeleton sk;
  const std::uint64_t count = r.count(kMaxNodes, "node count");
  if (!r.ok()) return fail(r.status().message());
  sk.nodes.reserve(static_cast<std::size_t>(count));
  for (std::uint64_t i = 0; i < count; ++i) {
    Node n;
    n.name = r.string(kMaxName);
    const std::uint64_t parent = r.varint();
    n.is_end_site = r.u8() != 0;
    for (int k = 0; k < 3; ++k) n.offset[k] = r.f64();
    const std::uint8_t channels = r.u8();
    if (!r.ok()) return fail(r.status().message());
    if (parent > i)
      return fail("node " + std::to_string(i) + " has parent " + std::to_string(parent - 1) + " (must precede it)");
    n.parent = static_cast<int>(parent) - 1;
    if (channels > 6 || (n.is_end_site && channels != 0))
      return fail("node " + std::to_string(i) + " has " + std::to_string(channels) + " channels");
    bool seen_position[3] = {false, false, false};
    for (std::uint8_t c = 0; c < channels; ++c) {
      const std::uint8_t id = r.u8();
      if (id > 5) return fail("node " + std::to_string(i) + ": unknown channel id " + std::to_string(id));
      if (id < 3 && seen_position[id]) return fail("node " + std::to_string(i) + ": a position channel listed twice");
      if (id < 3) seen_position[id] = true;
      n.channels.push_back(static_cast<Channel>(id));
    }
    if (n.parent >= 0 && sk.nodes[static_cast<std::size_t>(n.parent)].is_end_site) {
      return fail("node " + std::to_string(i) + " is a child of an End Site");
    }
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(n.offset[k])) return fail("node " + std::to_string(i) + " has a non-finite OFFSET");
    }
    sk.nodes.push_back(std::move(n));
  }
  if (!r.ok()) return fail(r.status().message());
  if (r.remaining() != 0) return fail("trailing bytes after the last node");
  sk.finalize();
  return sk;
}

}  // namespace motion::stream
