// Internal: the encoder's choices of an IKBP model revision 2 (docs/format.md,
// the IKBP parameter block), written in its parameter block.
#pragma once

namespace motion::codecs {

// Default damping of revision 2: this fraction of the skeleton height
// (docs/results.md, "IKBP revision 2").
inline constexpr double kDefaultLambdaFractionV2 = 0.05;
// Default weight of the velocity term of the tracks' and the tips' history prediction.
inline constexpr double kDefaultVelocityWeightV2 = 1.0;
inline constexpr double kDefaultTipVelocityWeightV2 = 1.0;

struct IkbpSettings {
  int revision = 1;  // 1: the version-1 model; 2: the paper's variables and tips
  // Revision 2: history prediction x1 + w (x1 - x2) of position channels,
  // fallback joints, joints off the chains and the IK's starting angles ...
  double velocity_weight = kDefaultVelocityWeightV2;
  // ... and of the tips (0: the paper's last-frame prediction).
  double tip_velocity_weight = kDefaultTipVelocityWeightV2;
};

}  // namespace motion::codecs
