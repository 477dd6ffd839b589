// Reading and writing BVH text.
//
//   motion::StatusOr<motion::Clip> clip = motion::read_bvh_file("walk.bvh");
//   if (!clip.ok()) std::cerr << clip.status().message();   // "walk.bvh:12:5: expected '{' ..."
//   motion::write_bvh_file(*clip, "copy.bvh");
//
// Values are kept as the doubles that parse from the text; the writer prints
// each in the shortest form that parses back to the same double, so
// read -> write -> read gives identical values. docs/bvh.md lists the dialects
// accepted, the position-channel rule and the refusals.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "motion/export.h"
#include "motion/skeleton.h"
#include "motion/status.h"

MOTION_API_BEGIN
namespace motion {

struct BvhReadOptions {
  // Forces the position-channel reading; unset = the rule of docs/bvh.md.
  std::optional<PositionRule> position_rule;
  // Deepest JOINT nesting accepted.
  int max_depth = 256;
  // Most nodes (joints + End Sites) accepted.
  int max_nodes = 100000;
};

// Parses BVH text. `source_name` prefixes error messages ("<name>:line:col: ...").
// Fails with kSyntax, kUnexpectedEnd, kBadNumber, kBadChannel, kDuplicateName,
// kTooDeep, kFrameCount, kFrameTime, kRowLength or kLimit; the message names the
// line and column (1-based) and what was expected.
StatusOr<Clip> parse_bvh(std::string_view text, const std::string& source_name = "<bvh>",
                         const BvhReadOptions& options = {});

// Reads and parses a file (kIo when it cannot be read).
StatusOr<Clip> read_bvh_file(const std::string& path, const BvhReadOptions& options = {});

// The rule docs/bvh.md describes: kReplace when the non-root joints that have
// position channels mostly repeat their OFFSET in frame 0, else kAdd.
PositionRule detect_position_rule(const Clip& clip);

// Writes BVH text (tab indentation, "\n" line ends, shortest round-trip numbers).
std::string format_bvh(const Clip& clip);

// Writes format_bvh(clip) to a file (kIo on failure).
Status write_bvh_file(const Clip& clip, const std::string& path);

// Reads a whole file into a string (kIo on failure).
StatusOr<std::string> read_file(const std::string& path);

}  // namespace motion
MOTION_API_END
