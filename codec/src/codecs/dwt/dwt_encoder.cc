#include "codecs/dwt/dwt_encoder.h"

#include <cmath>

#include "codecs/dwt/dwt_model.h"
#include "progressive/progressive_encoder.h"
#include "tracks/track_model.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

}  // namespace

StepPlan dwt_step_plan(const Clip& clip) {
  StepPlan plan;
  for (std::size_t i = 0; i < clip.skeleton.nodes.size(); ++i) {
    for (std::size_t c = 0; c < clip.skeleton.nodes[i].channels.size(); ++c) {
      plan.exponents.push_back(0);
      plan.owners.push_back(static_cast<int>(i));
    }
  }
  return plan;
}

StatusOr<EncodedStream> encode_dwt(const Clip& clip, stream::StreamHeader header, const std::vector<int>* given,
                                   bool favour_speed) {
  const std::vector<int> exponents = given ? *given : dwt_step_plan(clip).exponents;
  const ProgressiveSetup setup = dwt_setup(clip.skeleton, header.step, exponents);
  stream::ByteWriter w;
  write_geometry(w, Geometry{0, header.frames, header.segment_frames});
  write_exponents(w, exponents);
  header.params = w.take();
  const std::size_t channels = static_cast<std::size_t>(clip.channel_count());
  std::vector<bool> rotation;
  for (const Node& n : clip.skeleton.nodes) {
    for (Channel c : n.channels) rotation.push_back(is_rotation(c));
  }
  int first = 0;
  int frames = 0;
  ProgressiveSource source{[&](int f0, int n) { first = f0, frames = n; },
                           [&](int t) {
                             std::vector<double> x(at(frames));
                             for (int f = 0; f < frames; ++f) {
                               const double v = clip.values[at(first + f) * channels + at(t)];
                               x[at(f)] =
                                   f > 0 && rotation[at(t)] ? v + 360.0 * std::round((x[at(f - 1)] - v) / 360.0) : v;
                             }
                             return x;
                           },
                           [](int, const std::vector<double>&) {}};
  EncodedStream out;
  MOTION_RETURN_IF_ERROR(encode_progressive(clip.frames, setup, header, source, out, favour_speed));
  out.header = std::move(header);
  return out;
}

}  // namespace motion::codecs
