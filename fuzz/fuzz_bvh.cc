// libFuzzer target: the BVH reader (motion::parse_bvh) on arbitrary text.
//
// Checks: no crash, hang, leak or UB on any input; a refusal carries an error
// code of the reader's documented set; an accepted file is consistent (values
// = frames x channels, parents before children) and survives the writer: the
// text format_bvh prints parses back to the same skeleton and bit-identical
// values (docs/bvh.md), and is printed identically again.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "motion/bvh.h"
#include "motion/skeleton.h"

namespace {

// parse_bvh's codes (motion/bvh.h) are the contiguous, never renumbered kSyntax .. kLimit.
bool documented_bvh_error(motion::ErrorCode c) {
  return static_cast<int>(c) >= static_cast<int>(motion::ErrorCode::kSyntax) &&
         static_cast<int>(c) <= static_cast<int>(motion::ErrorCode::kLimit);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  motion::BvhReadOptions options;
  options.max_nodes = 2000;  // keeps one input's work small; the limit path is exercised too
  motion::StatusOr<motion::Clip> clip = motion::parse_bvh(text, "fuzz", options);
  if (!clip.ok()) {
    MOTION_FUZZ_CHECK(documented_bvh_error(clip.status().code()), clip.status().message().c_str());
    MOTION_FUZZ_CHECK(!clip.status().message().empty(), "a refusal without a message");
    return 0;
  }
  const motion::Clip& c = *clip;
  MOTION_FUZZ_CHECK(c.values.size() == static_cast<std::size_t>(c.frames) * static_cast<std::size_t>(c.channel_count()),
                    "values != frames x channels");
  for (int i = 0; i < c.skeleton.node_count(); ++i) {
    MOTION_FUZZ_CHECK(c.skeleton.nodes[static_cast<std::size_t>(i)].parent < i, "a parent after its child");
  }
  (void)motion::detect_position_rule(c);

  const std::string printed = motion::format_bvh(c);
  motion::BvhReadOptions again_options = options;
  again_options.position_rule = c.position_rule;
  motion::StatusOr<motion::Clip> again = motion::parse_bvh(printed, "printed", again_options);
  MOTION_FUZZ_CHECK(again.ok(), again.status().message().c_str());
  MOTION_FUZZ_CHECK(again->skeleton.same_as(c.skeleton), "the printed skeleton differs");
  MOTION_FUZZ_CHECK(again->frames == c.frames, "the printed frame count differs");
  MOTION_FUZZ_CHECK(again->frame_time == c.frame_time, "the printed frame time differs");
  MOTION_FUZZ_CHECK(again->values.size() == c.values.size() &&
                        (c.values.empty() ||
                         std::memcmp(again->values.data(), c.values.data(), c.values.size() * sizeof(double)) == 0),
                    "the printed values differ");
  MOTION_FUZZ_CHECK(motion::format_bvh(*again) == printed, "printing is not stable");
  return 0;
}
