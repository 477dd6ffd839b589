// Internal: the skeleton section of a stream, zstd-compressed.
//
// Serialised form (before compression): varint node count; per node: name
// (varint length + bytes), varint parent+1, u8 is_end_site, 3 x f64 OFFSET,
// u8 channel count, that many channel ids (motion/wire_ids.h).
#pragma once

#include <cstdint>
#include <vector>

#include "motion/skeleton.h"
#include "motion/status.h"

namespace motion::stream {

// The zstd-compressed serialisation of `sk`.
std::vector<std::uint8_t> write_skeleton_blob(const Skeleton& sk);

// Parses a blob written by write_skeleton_blob; `base` is its offset in the
// stream, for messages. Fails with kCorrupt/kTruncated naming the offset.
StatusOr<Skeleton> read_skeleton_blob(const std::uint8_t* data, std::size_t size, std::size_t base);

}  // namespace motion::stream
