// Internal: CRC-32C (Castagnoli), the checksum of stream headers and segments.
#pragma once

#include <cstddef>
#include <cstdint>

namespace motion::stream {

// CRC-32C of `size` bytes, continuing from `crc` (0 to start).
std::uint32_t crc32c(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace motion::stream
