// Internal: the framing every codec's chunk shares: a u32 checksum of the
// values the chunk decodes to, then the coded bytes (docs/format.md).
#pragma once

#include <cstdint>
#include <vector>

namespace motion::codecs {

// A chunk's bytes and the coder (stream::kCoderRange, kCoderRans) that wrote them.
struct CodedChunk {
  std::vector<std::uint8_t> bytes;
  std::uint8_t coder = 0;
};

// Decoded-value checksum that ends every channel chunk: CRC-32C of the
// segment's decoded doubles (little-endian), so a decoder whose arithmetic
// differs from the encoder's fails instead of returning wrong values.
// `crc` continues an earlier checksum.
std::uint32_t values_checksum(const double* rows, int frames, int channels, int stride, std::uint32_t crc = 0);

// A chunk: the u32 checksum of its decoded values, then the coded bytes.
std::vector<std::uint8_t> with_checksum(std::uint32_t crc, const std::vector<std::uint8_t>& coded);
// The checksum at the start of a chunk of at least 4 bytes.
std::uint32_t chunk_checksum(const std::uint8_t* data);

}  // namespace motion::codecs
