// Turning a stream into another stream of part of it, for readers that hand
// out streams (the motion_library table's `clip` column).
//
//   motion::StatusOr<std::vector<std::uint8_t>> part = motion::encode_part(stream.data(), stream.size(), 1, 100, 199);
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "motion/codec.h"
#include "motion/export.h"
#include "motion/status.h"

MOTION_API_BEGIN
namespace motion {

// A stream of the frames f = k x 2^level of [from, to] (0-based, inclusive),
// as decode_stream_level gives them, with the source's codec, segment
// length and wavelet levels (progressive sources); lossless sources stay lossless, max-error sources are coded in
// max-error mode at the source's bound and shell (so the part decodes within
// the bound of decode_stream_level's frames), step sources at the source's
// step (IKBP at its lambda, and a version-2 IKBP source at its revision and
// weights). When [from, to] is the whole clip: the
// source's own bytes at level 0, preview_stream at other levels. `stream`
// needs the header and the chunks needed_chunks(info, level, from, to) only.
// Fails as read_stream_info, decode_stream_level (range, level), preview_stream
// and encode_clip do. `layer`: a layered stream's quality layers 0..layer only
// (beyond the last: all; the stream needs the chunks needed_chunks names for it).
StatusOr<std::vector<std::uint8_t>> encode_part(const std::uint8_t* stream, std::size_t size, int level, int from,
                                                int to, int layer = kFullQuality);

}  // namespace motion
MOTION_API_END
