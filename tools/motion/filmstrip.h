// Filmstrip thumbnails: N evenly spaced poses of a clip side by side, drawn
// with cairo (bones as lines, joints as dots), as PNG bytes. Used by
// `motion thumbnail` and by `motion serve` for the clip list.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motion/skeleton.h"
#include "motion/status.h"

namespace motion::cli {

enum class FilmstripView { kFront, kSide, kTop };

struct FilmstripOptions {
  int poses = 6;     // 1..64
  int width = 960;   // pixels, 16..4096
  int height = 160;  // pixels, 16..4096
  FilmstripView view = FilmstripView::kFront;
};

// Limits of the options above, checked by draw_filmstrip.
inline constexpr int kMaxFilmstripPoses = 64;
inline constexpr int kMinFilmstripPixels = 16;
inline constexpr int kMaxFilmstripPixels = 4096;

// Parses "front", "side" or "top".
bool parse_filmstrip_view(const std::string& name, FilmstripView* out);

// Where one node of one pose was drawn (pixel coordinates, y down).
struct DrawnJoint {
  int pose;
  int frame;
  int node;
  double x;
  double y;
};

// Draws the strip; `drawn` (may be null) receives every joint's pixel centre.
// kInvalidArgument for options out of range or a clip without frames.
StatusOr<std::vector<std::uint8_t>> draw_filmstrip(const Clip& clip, const FilmstripOptions& options,
                                                   std::vector<DrawnJoint>* drawn = nullptr);

}  // namespace motion::cli
