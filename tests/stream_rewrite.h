// Test helper: a stream re-serialised after an edit of its header (and chunk
// bytes), with fresh checksums, so the edit reaches the checks behind them.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "stream/stream_header.h"

namespace motion_test {

// edit(header, chunks): chunks[i] are chunk i's bytes, in index order.
template <typename Edit>
std::vector<std::uint8_t> rewrite_stream(const std::vector<std::uint8_t>& bytes, Edit edit) {
  motion::StatusOr<motion::stream::StreamHeader> h = motion::stream::parse_stream_header(bytes.data(), bytes.size());
  EXPECT_TRUE(h.ok());
  if (!h.ok()) return {};
  std::vector<std::vector<std::uint8_t>> chunks;
  for (const motion::stream::ChunkEntry& c : h->chunks) {
    chunks.emplace_back(bytes.begin() + static_cast<std::ptrdiff_t>(c.offset),
                        bytes.begin() + static_cast<std::ptrdiff_t>(c.offset + c.size));
  }
  edit(*h, chunks);
  return motion::stream::write_stream(*h, chunks);
}

}  // namespace motion_test
