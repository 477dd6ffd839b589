#include "channels/channel_params.h"

#include <algorithm>
#include <cmath>

#include "stream/byte_reader.h"
#include "stream/byte_writer.h"

namespace motion::codecs {

StatusOr<ChannelSetup> channel_setup_from_params(const stream::StreamHeader& h, const std::string& codec) {
  ChannelSetup s;
  s.mode = h.mode;
  describe_channels(h.skeleton, &s);
  stream::ByteReader r = stream::params_reader(h);
  const std::uint64_t channels = r.varint();
  if (!r.ok() || channels != s.classes.size())
    return stream::params_error(h, codec, "channel count does not match the skeleton");
  if (h.mode != CodingMode::kLossless) {
    if (!(h.step > 0)) return stream::params_error(h, codec, "the base step must be positive");
    s.steps.resize(s.classes.size());
    for (double& step : s.steps) {
      const int e = static_cast<std::int8_t>(r.u8());
      step = h.step * std::exp2(e / 4.0);
    }
    if (!r.ok()) return stream::params_error(h, codec, r.status().message());
  }
  return s;
}

std::vector<std::uint8_t> channel_params(CodingMode mode, int channels, const std::vector<int>& exponents) {
  stream::ByteWriter params;
  params.varint(static_cast<std::uint64_t>(channels));
  if (mode != CodingMode::kLossless) {
    for (int e : exponents) params.u8(static_cast<std::uint8_t>(static_cast<std::int8_t>(std::clamp(e, -127, 127))));
  }
  return params.take();
}

}  // namespace motion::codecs
