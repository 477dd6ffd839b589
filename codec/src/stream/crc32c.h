// Internal: CRC-32C (Castagnoli), the checksum of stream headers and segments.
#pragma once

#include <cstddef>
#include <cstdint>

namespace motion::stream {

// CRC-32C of `size` bytes, continuing from `crc` (0 to start): the SSE 4.2 instruction
// where the CPU has it (x86-64), else crc32c_portable; the two agree on every input.
std::uint32_t crc32c(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);
// The same by tables (slicing by 4), on any CPU.
std::uint32_t crc32c_portable(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace motion::stream
