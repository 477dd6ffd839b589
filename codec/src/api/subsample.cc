#include "api/subsample.h"

#include <cstddef>

namespace motion {

Clip subsample_clip(const Clip& clip, int from, int level) {
  const int stride = 1 << level;
  Clip out;
  out.skeleton = clip.skeleton;
  out.position_rule = clip.position_rule;
  out.frame_time = clip.frame_time * stride;
  const std::size_t channels = static_cast<std::size_t>(clip.channel_count());
  const int first = (from + stride - 1) / stride * stride;
  for (int f = first; f < from + clip.frames; f += stride) {
    const auto row = clip.values.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(f - from) * channels);
    out.values.insert(out.values.end(), row, row + static_cast<std::ptrdiff_t>(channels));
    ++out.frames;
  }
  return out;
}

}  // namespace motion
