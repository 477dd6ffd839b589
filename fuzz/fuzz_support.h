// What the fuzz targets share (docs/reliability.md, "Fuzzing"): the failure
// macro, the checksum repair that lets mutated streams reach the decoders, and
// the in-process SQLite connection with the extension registered.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "motion/status.h"
#include "stream/crc32c.h"
#include "stream/stream_header.h"

namespace motion_fuzz {

// A broken promise: print what and where, then abort (libFuzzer keeps the input).
#define MOTION_FUZZ_CHECK(cond, what)                                                                 \
  do {                                                                                                \
    if (!(cond)) {                                                                                    \
      std::fprintf(stderr, "fuzz check failed at %s:%d: %s (%s)\n", __FILE__, __LINE__, what, #cond); \
      std::abort();                                                                                   \
    }                                                                                                 \
  } while (0)

inline std::uint32_t load_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline void store_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void put_varint(std::vector<std::uint8_t>* out, std::uint64_t v) {
  while (v >= 0x80) {
    out->push_back(static_cast<std::uint8_t>(v | 0x80));
    v >>= 7;
  }
  out->push_back(static_cast<std::uint8_t>(v));
}

// Rewrites the header CRC and every chunk CRC of `s` so that a mutation of
// the header body or of a chunk's bytes is seen by the code behind the
// checksums (a random mutation otherwise fails the first CRC almost always).
// Leaves `s` as it is when its header does not parse, or when the chunk index
// is not in canonical varint form (then only the header CRC is repaired).
inline void repair_checksums(std::vector<std::uint8_t>* s) {
  std::vector<std::uint8_t>& b = *s;
  if (b.size() < motion::stream::kPrefixSize + 4) return;
  const std::size_t h = load_u32(b.data() + 8);
  if (h < motion::stream::kPrefixSize + 4 || h > b.size()) return;
  store_u32(b.data() + h - 4, motion::stream::crc32c(b.data(), h - 4));
  motion::StatusOr<motion::stream::StreamHeader> parsed = motion::stream::parse_stream_header(b.data(), b.size());
  if (!parsed.ok()) return;
  // The chunk index ends the header body: re-encode it and patch it in place
  // when the bytes there are exactly that encoding.
  std::vector<std::uint8_t> index;
  std::vector<std::size_t> crc_at;
  for (const motion::stream::ChunkEntry& c : parsed->chunks) {
    put_varint(&index, c.first_frame);
    put_varint(&index, c.frames);
    index.push_back(c.level);
    put_varint(&index, c.size);
    crc_at.push_back(index.size());
    for (int i = 0; i < 4; ++i) index.push_back(0);
  }
  if (index.size() + motion::stream::kPrefixSize + 4 > h) return;
  const std::size_t start = h - 4 - index.size();
  for (std::size_t k = 0; k < parsed->chunks.size(); ++k) {
    const motion::stream::ChunkEntry& c = parsed->chunks[k];
    std::uint32_t crc = c.crc;
    if (c.offset + c.size <= b.size()) crc = motion::stream::crc32c(b.data() + c.offset, c.size);
    store_u32(index.data() + crc_at[k], crc);
  }
  for (std::size_t i = 0; i < index.size(); ++i) {
    const bool in_crc = [&] {
      for (std::size_t a : crc_at) {
        if (i >= a && i < a + 4) return true;
      }
      return false;
    }();
    if (!in_crc && b[start + i] != index[i]) return;  // not canonical: keep the stream's own CRCs
  }
  std::memcpy(b.data() + start, index.data(), index.size());
  store_u32(b.data() + h - 4, motion::stream::crc32c(b.data(), h - 4));
}

}  // namespace motion_fuzz
