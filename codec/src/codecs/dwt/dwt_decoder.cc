#include "codecs/dwt/dwt_decoder.h"

#include <string>

#include "codecs/dwt/dwt_model.h"
#include "tracks/track_model.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

}  // namespace

StatusOr<ProgressiveCodec> dwt_codec(const stream::StreamHeader& h) {
  stream::ByteReader r = stream::params_reader(h);
  Geometry geometry;
  MOTION_RETURN_IF_ERROR(read_geometry(h, r, &geometry));
  std::vector<int> exponents;
  Status st = read_exponents(r, &exponents);
  if (!st.ok()) return stream::params_error(h, "DWT", st.message());
  const std::size_t channels = static_cast<std::size_t>(h.skeleton.channel_count());
  if (exponents.size() != channels || r.remaining() != 0) {
    return stream::params_error(
        h, "DWT", std::to_string(exponents.size()) + " step exponents for " + std::to_string(channels) + " channels");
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
