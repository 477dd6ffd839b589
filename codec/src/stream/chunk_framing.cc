#include "stream/chunk_framing.h"

#include <bit>
#include <cstddef>

#include "stream/crc32c.h"

namespace motion::codecs {

std::uint32_t values_checksum(const double* rows, int frames, int channels, int stride, std::uint32_t crc) {
  // The CRC of each value's 8 bytes, little endian, in row order: on a little-endian host
  // those are the bytes of the row in memory, checked in one call per row.
  if constexpr (std::endian::native == std::endian::little) {
    const std::size_t row_bytes = static_cast<std::size_t>(channels) * sizeof(double);
    if (stride == channels) {  // one block
      return stream::crc32c(reinterpret_cast<const std::uint8_t*>(rows), row_bytes * static_cast<std::size_t>(frames),
                            crc);
    }
    for (int f = 0; f < frames; ++f)
      crc = stream::crc32c(reinterpret_cast<const std::uint8_t*>(rows + static_cast<std::size_t>(f) * stride),
                           row_bytes, crc);
    return crc;
  } else {
    std::uint8_t buf[8];
    for (int f = 0; f < frames; ++f) {
      for (int c = 0; c < channels; ++c) {
        const std::uint64_t bits = std::bit_cast<std::uint64_t>(rows[static_cast<std::size_t>(f) * stride + c]);
        for (int i = 0; i < 8; ++i) buf[i] = static_cast<std::uint8_t>(bits >> (8 * i));
        crc = stream::crc32c(buf, 8, crc);
      }
    }
    return crc;
  }
}

std::vector<std::uint8_t> with_checksum(std::uint32_t crc, const std::vector<std::uint8_t>& coded) {
  std::vector<std::uint8_t> out;
  out.reserve(coded.size() + 4);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(crc >> (8 * i)));
  out.insert(out.end(), coded.begin(), coded.end());
  return out;
}

std::uint32_t chunk_checksum(const std::uint8_t* data) {
  return static_cast<std::uint32_t>(data[0]) | (static_cast<std::uint32_t>(data[1]) << 8) |
         (static_cast<std::uint32_t>(data[2]) << 16) | (static_cast<std::uint32_t>(data[3]) << 24);
}

}  // namespace motion::codecs
