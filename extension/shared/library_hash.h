// The content hash of the motion_library table (docs/library.md): FNV-1a,
// 64 bits, over the bytes a clip was inserted from (the BVH file's bytes, or
// the stream BLOB's). Shared by the extension and `motion import`, which
// must agree forever: the stored hashes decide what a re-import skips.
#pragma once

#include <cstddef>
#include <cstdint>

namespace motion::library {

inline constexpr std::uint64_t kFnvOffsetBasis = 0xcbf29ce484222325ULL;
inline constexpr std::uint64_t kFnvPrime = 0x100000001b3ULL;

// FNV-1a of `size` bytes at `data`, continuing from `hash` (start: kFnvOffsetBasis).
inline std::uint64_t content_hash(const void* data, std::size_t size, std::uint64_t hash = kFnvOffsetBasis) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= p[i];
    hash *= kFnvPrime;
  }
  return hash;
}

// The hash as SQLite stores it: the same 64 bits as a signed integer.
inline std::int64_t content_hash_sql(const void* data, std::size_t size) {
  return static_cast<std::int64_t>(content_hash(data, size));
}

}  // namespace motion::library
