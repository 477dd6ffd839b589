// The pose feature of motion_nearest (docs/pose.md): per frame, the positions
// of five end effectors (head, left hand, right hand, left foot, right foot)
// relative to the root in the root's heading-aligned frame, in units of the
// skeleton's height, quantised; their velocities are derived from the
// positions of the neighbouring frames. Effectors are matched by role from
// the clip's geometry (highest chain end, lowest ends, lateral side), not by
// name, so clips of different skeletons compare.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "motion/skeleton.h"
#include "motion/status.h"

namespace motion::sql::pose {

inline constexpr int kEffectors = 5;                    // head, left hand, right hand, left foot, right foot
inline constexpr int kPositionValues = 3 * kEffectors;  // 15 stored values per frame
inline constexpr int kLanes = 32;             // a frame's feature in memory: 15 positions, 15 velocities, 2 zeros
inline constexpr int kStepsPerHeight = 1024;  // the unit of the values: 1/1024 of the skeleton's height
inline constexpr int kMaxValue = 4095;        // values are clamped to +-4095 (4 heights): sums fit int32
// Positions are quantised to kStoredStep units, 1/256 of the height (BLOB version 2;
// version 1 kept 1/1024, every unit): multiples of kStoredStep within +-kMaxStored steps.
inline constexpr int kStoredStep = 4;
inline constexpr int kMaxStored = kMaxValue / kStoredStep;  // 1023
inline constexpr double kVelocitySeconds = 0.1;  // a velocity enters the distance as its displacement over 0.1 s
// The central difference of a velocity reaches this far on each side (at least a frame):
// 1 frame at 30 fps, 4 at 120 fps, so that a position step weighs the same at any rate.
inline constexpr double kVelocityReach = 1.0 / 30;

// The roles' names in docs and in motion_effectors' JSON, in feature order.
const char* role_name(int role);

// Which node plays each role, and what the features are measured against.
struct Roles {
  int root = -1;                           // the lowest common ancestor of the head and the feet
  std::array<int, kEffectors> effector{};  // node indices, in role order
  double height = 0;                       // chain length root..head end + mean of root..foot ends (offsets)
  // The root's forward direction in its own frame (the feet's toe direction, averaged).
  double forward_local[3] = {0, 0, 1};
};

// The roles of a clip's skeleton, from its decoded frames; kInvalidArgument
// naming what is missing when it has no such five ends (not a humanoid).
StatusOr<Roles> find_roles(const Clip& clip);

// The stored features: frames x kPositionValues quantised positions, frame-major,
// in units of 1/kStepsPerHeight (compute_features: multiples of kStoredStep).
struct Features {
  Roles roles;
  int frames = 0;
  double frame_time = 0;
  std::vector<std::int16_t> q;
};

// The features of every frame of a decoded clip.
StatusOr<Features> compute_features(const Clip& clip);

// The in-memory form of frames of one clip: frames x kLanes values (positions,
// then velocities from the central difference over kVelocityReach each side,
// one-sided at the ends, over kVelocitySeconds, quantised the same way; then zeros).
void expand_features(const std::int16_t* q, int frames, double frame_time, std::int16_t* out);

// The squared distance of two expanded features (exact: int32 cannot overflow, kMaxValue).
inline std::int32_t feature_distance(const std::int16_t* a, const std::int16_t* b) {
  // |a - b| <= 2 x kMaxValue fits int16: g++ turns the sum of int16 products into pmaddwd.
  std::int32_t d = 0;
  for (int i = 0; i < kLanes; ++i) {
    const auto x = static_cast<std::int16_t>(a[i] - b[i]);
    d += std::int32_t{x} * std::int32_t{x};
  }
  return d;
}

// The distance motion_nearest reports: sqrt(squared) in skeleton heights.
double reported_distance(std::int32_t squared);

// The <table>_pose.data BLOB of a clip's features: a version byte (2), the
// root's and the five effectors' node indices (u16 each), the frame count
// (u32), then per block of 64 frames and per position value the predictor (1
// bit: the previous frame, or the line through the two previous), a Rice
// parameter k (5 bits) and the Rice codes (quotient in unary, k low bits) of
// the zigzag residuals of the values in steps of kStoredStep; bits LSB first.
// Version 1 (before 2026-12-17): blocks of 32 frames, values in units.
// `f.q` must hold multiples of kStoredStep (compute_features' values).
std::vector<std::uint8_t> pack_features(const Features& f);
// Back (either version): kCorrupt naming what is wrong for a BLOB that is not one.
StatusOr<Features> unpack_features(const std::uint8_t* data, std::size_t size, double frame_time);
// The version byte of a BLOB (0 when empty).
int features_version(const std::uint8_t* data, std::size_t size);

}  // namespace motion::sql::pose
