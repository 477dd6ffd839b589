// Procedural motion: the bundled default clips and the project's own golden data.
//
// The repository may not carry the corpus, so the main job, the examples and
// the golden streams use motion generated here: deterministic (same bytes on
// every machine: only +, -, *, / and std::sin/std::cos of exactly representable
// inputs, rounded to 1e-6 before use) and shaped like the corpus's exporters.
#pragma once

#include <string>
#include <vector>

#include "motion/export.h"
#include "motion/skeleton.h"

MOTION_API_BEGIN
namespace motion {

// Skeleton dialects the generator imitates.
enum class SynthStyle {
  kCmu,     // root 6 channels, others 3 (Zrotation Yrotation Xrotation), zero-length links, 120 fps
  kBandai,  // every joint 6 channels (positions repeat OFFSET), ZXY, End Sites at 0 0 0, 30 fps
};

// Actions the generator knows.
enum class SynthAction {
  kWalk,   // a walk cycle moving forward along +Z
  kDance,  // a spin with the arms raised overhead (shoulder swings near 180 degrees)
  kKick,   // standing, then a front kick with the right leg
};

struct SynthClip {
  std::string name;  // e.g. "walk_cmu"
  Clip clip;
};

// One clip of `frames` frames (>= 1) at the style's frame rate.
Clip synth_clip(SynthStyle style, SynthAction action, int frames);

// The bundled default clips: walk_cmu, dance_bandai, kick_bandai, walk_bandai.
std::vector<SynthClip> builtin_clips();

}  // namespace motion
MOTION_API_END
