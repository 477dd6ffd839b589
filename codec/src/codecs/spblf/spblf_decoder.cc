#include "codecs/spblf/spblf_decoder.h"

#include "channels/channel_decoder.h"
#include "channels/channel_params.h"

namespace motion::codecs {

Status decode_spblf_chunk(const stream::StreamHeader& header, std::size_t index, const std::uint8_t* data,
                          std::size_t size, double* rows) {
  MOTION_ASSIGN_OR_RETURN(ChannelSetup setup, channel_setup_from_params(header, "SPBLF"));
  const stream::ChunkEntry& c = header.chunks[index];
  return decode_channel_segment(setup, data, size, c.offset, static_cast<int>(c.frames), setup.channels(), rows,
                                c.coder);
}

}  // namespace motion::codecs
