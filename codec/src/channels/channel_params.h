// Internal: the parameter block of the channel codecs (SPBLF, IBKF, and every
// lossless stream): varint channel count C; in step modes, C signed bytes e_c
// giving each channel's step as base_step * 2^(e_c / 4).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "channels/channel_model.h"
#include "motion/status.h"
#include "stream/stream_header.h"

namespace motion::codecs {

// The parameter block above: channel count, and the step exponents in step modes.
std::vector<std::uint8_t> channel_params(CodingMode mode, int channels, const std::vector<int>& exponents);
// The channel setup a parameter block describes (steps in step modes);
// kCorrupt messages start with `codec` (e.g. "SPBLF").
StatusOr<ChannelSetup> channel_setup_from_params(const stream::StreamHeader& h, const std::string& codec);

}  // namespace motion::codecs
