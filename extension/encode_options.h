// motion_encode's options: a JSON object read into motion::EncodeOptions.
//
//   {"codec":"ikbp","max_error":0.1}   {"codec":"spblf","lossless":true}
//   {"codec":"fkbc","step":0.5,"levels":3,"roi_joints":["LeftHand"],"roi_frames":[[0,99]]}
//
// Keys: codec ("spblf", "ikbp", "fkbc", ...), at most one of lossless (true),
// max_error (> 0, file length units) and step (> 0), segment (frames, >= 1),
// shell (>= 0), lambda (>= 0), levels (wavelet levels, >= 0), roi_joints (joint names) and
// roi_frames ([from, to] pairs, 0-based, inclusive). No mode key: max-error
// mode at the default bound, as on the command line.
#pragma once

#include <string_view>

#include "motion/codec.h"
#include "motion/status.h"

namespace motion::sql {

// Parses `json`. Fails with kInvalidArgument: "options: offset N: <what was
// expected>" for malformed JSON, "options: <key> ..." for a bad key or value.
StatusOr<EncodeOptions> parse_encode_options(std::string_view json);

}  // namespace motion::sql
