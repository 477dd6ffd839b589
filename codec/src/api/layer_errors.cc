#include "api/layer_errors.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "api/subsample.h"
#include "motion/codec.h"
#include "motion/metrics.h"
#include "stream/stream_header.h"

namespace motion {
namespace {

// The float nearest x that is not below it: the table may round a bound up, never down.
float at_least(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

}  // namespace

Status measure_layer_errors(const Clip& clip, double shell, std::vector<std::uint8_t>* stream) {
  MOTION_ASSIGN_OR_RETURN(stream::StreamHeader h, stream::parse_stream_header(stream->data(), stream->size()));
  if (h.layer_steps.empty()) return Status();
  std::vector<float> table;
  for (int level = 0; level <= h.levels; ++level) {
    const Clip original = subsample_clip(clip, 0, level);
    for (int layer = 0; layer < h.layers; ++layer) {
      MOTION_ASSIGN_OR_RETURN(Clip back, decode_stream_level(stream->data(), stream->size(), level, 0,
                                                             static_cast<int>(h.frames) - 1, layer));
      MOTION_ASSIGN_OR_RETURN(ErrorReport err, compare_clips(original, back, shell));
      table.push_back(at_least(std::max(err.max_position_error, err.max_shell_error)));
      table.push_back(at_least(err.mean_position_error));
    }
  }
  std::vector<std::vector<std::uint8_t>> chunks;
  for (const stream::ChunkEntry& c : h.chunks) {
    const auto first = stream->begin() + static_cast<std::ptrdiff_t>(c.offset);
    chunks.emplace_back(first, first + static_cast<std::ptrdiff_t>(c.size));
  }
  h.layer_errors = std::move(table);
  *stream = stream::write_stream(h, chunks);
  return Status();
}

}  // namespace motion
