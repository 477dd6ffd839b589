// The encode options as a JSON object: what motion_encode(bvh, '{...}') and
// motion_library(options='{...}') read and `motion import` writes
// (docs/sql.md lists the keys: those of motion/encode_option_table.h).
//
//   {"codec":"ikbp","max_error":0.1}   {"codec":"spblf","lossless":true}
//   {"codec":"fkbc","step":0.5,"levels":3,"roi_joints":["LeftHand"],"roi_frames":[[0,99]]}
#pragma once

#include <string>
#include <string_view>

#include "motion/codec.h"
#include "motion/encode_option_table.h"
#include "motion/status.h"

namespace motion {

// Parses `json` (nlohmann-json) and sets each key's option. Fails with
// kInvalidArgument: "options: offset N: <what>" for malformed JSON (N counts
// bytes from 0), "options: <what>" for an unknown or repeated key, a value of
// the wrong type or out of range, or options that do not go together.
StatusOr<EncodeOptions> parse_encode_options_json(std::string_view json);

// The JSON object of `options` that parse_encode_options_json reads back: the
// codec, then the options not at their defaults, in table order.
std::string encode_options_json(const EncodeOptions& options);

// `error` with its options named as JSON keys, as a kInvalidArgument Status
// "options: <message>".
Status options_json_error(const OptionError& error);

}  // namespace motion
