// DWT, the paper's wavelet baseline: the 9/7 transform straight on each
// channel (rotations unwrapped over time), one step for every channel unless
// the max-error search adjusts them.
#include <cmath>

#include "codecs/fkbc.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

ProgressiveSetup dwt_setup(const Skeleton& sk, double step, const std::vector<int>& exponents) {
  ProgressiveSetup setup;
  for (const Node& n : sk.nodes) {
    for (Channel c : n.channels) {
      const std::size_t k = setup.tracks.size();
      setup.tracks.push_back(WaveletTrack{is_rotation(c) ? 1 : 0, step * std::exp2(exponents[k] / 4.0), false});
    }
  }
  return setup;
}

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

StatusOr<EncodedStream> encode_dwt(const Clip& clip, stream::StreamHeader header, const std::vector<int>* given) {
  if (header.mode == CodingMode::kLossless) return encode_spblf(clip, std::move(header));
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
                               x[at(f)] = f > 0 && rotation[at(t)] ? v + 360.0 * std::round((x[at(f - 1)] - v) / 360.0) : v;
                             }
                             return x;
                           },
                           [](int, const std::vector<double>&) {}};
  EncodedStream out;
  MOTION_RETURN_IF_ERROR(encode_progressive(clip.frames, setup, header, source, out));
  out.header = std::move(header);
  return out;
}

StatusOr<ProgressiveCodec> dwt_codec(const stream::StreamHeader& h) {
  stream::ByteReader r = stream::params_reader(h);
  Geometry geometry;
  MOTION_RETURN_IF_ERROR(read_geometry(h, r, &geometry));
  std::vector<int> exponents;
  Status st = read_exponents(r, &exponents);
  if (!st.ok()) return stream::params_error(h, "DWT", st.message());
  const std::size_t channels = static_cast<std::size_t>(h.skeleton.channel_count());
  if (exponents.size() != channels || r.remaining() != 0) {
    return stream::params_error(h, "DWT", std::to_string(exponents.size()) + " step exponents for " + std::to_string(channels) +
                                              " channels");
  }
  if (!(h.step > 0)) return stream::params_error(h, "DWT", "the base step must be positive");
  ProgressiveCodec codec;
  codec.setup = dwt_setup(h.skeleton, h.step, exponents);
  codec.setup.geometry = geometry;
  codec.to_rows = [channels](const std::vector<std::vector<double>>& signals, int frames, double* rows) -> Status {
    for (int f = 0; f < frames; ++f) {
      for (std::size_t c = 0; c < channels; ++c) rows[at(f) * channels + c] = signals[c][at(f)];
    }
    return Status();
  };
  return codec;
}

}  // namespace motion::codecs
