#include "codecs/spblf/spblf_encoder.h"

#include <algorithm>

#include "channels/channel_params.h"
#include "quant/step_hierarchy.h"

namespace motion::codecs {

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

StatusOr<EncodedStream> encode_channel_codec(const Clip& clip, stream::StreamHeader header,
                                             const std::vector<int>* given, const std::string& codec, SegmentCoder code,
                                             LosslessCoder lossless) {
  const std::vector<int> exponents = given ? *given : spblf_step_plan(clip.skeleton, header.shell).exponents;
  EncodedStream out;
  const int channels = clip.channel_count();
  header.params = channel_params(header.mode, channels, exponents);
  MOTION_ASSIGN_OR_RETURN(ChannelSetup setup, channel_setup_from_params(header, codec));
  setup.lossless_coder = lossless;
  MOTION_RETURN_IF_ERROR(encode_segments(clip.frames, header, out, [&](int first, int frames) {
    return code(setup, clip.frame(first), frames, channels, &out.log);
  }));
  out.header = std::move(header);
  return out;
}

StatusOr<EncodedStream> encode_spblf(const Clip& clip, stream::StreamHeader header, const std::vector<int>* given,
                                     LosslessCoder lossless) {
  return encode_channel_codec(clip, std::move(header), given, "SPBLF", encode_channel_segment, lossless);
}

}  // namespace motion::codecs
