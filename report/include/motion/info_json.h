// The JSON summaries of a stream and of a clip, as `motion info` prints them
// and as the SQL function motion_info() returns them.
//
//   {"format":"motion","codec":"ikbp","frames":120,"frame_time":0.0083333,...}
//   {"format":"bvh","frames":2,"frame_time":0.5,"joints":2,...}
#pragma once

#include <string>

#include "motion/codec.h"
#include "motion/skeleton.h"

namespace motion {

// One JSON object (no trailing newline) describing a stream's header: format,
// codec, frames, frame_time, joints, channels, segments, segment_frames,
// bytes, header_bytes, mode, the mode's step/max_error/shell, position_channels.
std::string stream_info_json(const StreamInfo& info);

// One JSON object (no trailing newline) describing a parsed BVH clip: format,
// frames, frame_time, joints, channels, end_effectors (names), height,
// position_channels.
std::string clip_info_json(const Clip& clip);

}  // namespace motion
