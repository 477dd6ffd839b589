#include "codecs/spblf.h"

#include <algorithm>
#include <cmath>

#include "codecs/channel_decoder.h"
#include "codecs/step_hierarchy.h"
#include "stream/byte_reader.h"
#include "stream/byte_writer.h"

namespace motion::codecs {

StatusOr<ChannelSetup> channel_setup_from_params(const stream::StreamHeader& h, const std::string& codec) {
  ChannelSetup s;
  s.mode = h.mode;
  describe_channels(h.skeleton, &s);
  stream::ByteReader r = stream::params_reader(h);
  const std::uint64_t channels = r.varint();
  if (!r.ok() || channels != s.classes.size()) return stream::params_error(h, codec, "channel count does not match the skeleton");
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

StepPlan spblf_step_plan(const Skeleton& sk, double shell) {
  const std::vector<double> reach = node_reaches(sk);
  const double ref = reference_arm(sk, reach);
  StepPlan plan;
  plan.exponents.assign(static_cast<std::size_t>(sk.channel_count()), 0);
  plan.owners.assign(static_cast<std::size_t>(sk.channel_count()), 0);
  for (std::size_t i = 0; i < sk.nodes.size(); ++i) {
    const Node& n = sk.nodes[i];
    for (std::size_t c = 0; c < n.channels.size(); ++c) {
      const std::size_t k = static_cast<std::size_t>(n.first_channel) + c;
      plan.exponents[k] = is_rotation(n.channels[c]) ? step_exponent(ref, std::max(reach[i], shell)) : 0;
      plan.owners[k] = static_cast<int>(i);
    }
  }
  return plan;
}

StatusOr<EncodedStream> encode_channel_codec(const Clip& clip, stream::StreamHeader header, const std::vector<int>* given,
                                             const std::string& codec, SegmentCoder code) {
  const std::vector<int> exponents = given ? *given : spblf_step_plan(clip.skeleton, header.shell).exponents;
  EncodedStream out;
  const int channels = clip.channel_count();
  header.params = channel_params(header.mode, channels, exponents);
  MOTION_ASSIGN_OR_RETURN(ChannelSetup setup, channel_setup_from_params(header, codec));
  MOTION_RETURN_IF_ERROR(encode_segments(clip.frames, header, out, [&](int first, int frames) {
    return code(setup, clip.frame(first), frames, channels, &out.log);
  }));
  out.header = std::move(header);
  return out;
}

StatusOr<EncodedStream> encode_spblf(const Clip& clip, stream::StreamHeader header, const std::vector<int>* given) {
  return encode_channel_codec(clip, std::move(header), given, "SPBLF", encode_channel_segment);
}

Status decode_spblf_chunk(const stream::StreamHeader& header, std::size_t index, const std::uint8_t* data,
                          std::size_t size, double* rows) {
  MOTION_ASSIGN_OR_RETURN(ChannelSetup setup, channel_setup_from_params(header, "SPBLF"));
  const stream::ChunkEntry& c = header.chunks[index];
  return decode_channel_segment(setup, data, size, c.offset, static_cast<int>(c.frames), setup.channels(), rows);
}

}  // namespace motion::codecs
