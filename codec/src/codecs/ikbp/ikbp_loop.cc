#include "codecs/ikbp/ikbp_loop.h"

#include <cmath>
#include <memory>

#include "codecs/ikbp/ikbp_jacobian.h"
#include "core/work_budget.h"
#include "motion/kinematics.h"
#include "predict/ik_predictor.h"
#include "stream/chunk_framing.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

}  // namespace

std::uint32_t converted_checksum(const ConvertedClip& c) {
  return values_checksum(c.angles.data(), static_cast<int>(c.angles.size()), 1, 1) ^
         (values_checksum(c.positions.data(), static_cast<int>(c.positions.size()), 1, 1) * 0x9E3779B1u);
}

namespace {

// The decoded state of the segment.
struct Segment {
  const TrackModel& m;
  ConvertedClip& conv;
  std::vector<std::vector<Eigen::Vector3d>> tips;  // per frame
  std::vector<int> prev_bucket;
  PlaceCache places;

  double& slot(int frame, const Track& t) {
    if (t.kind == kTrackPosition) return conv.positions[at(frame) * m.position_channels.size() + at(t.position)];
    if (t.kind == kTrackTip) return tips[at(frame)][at(t.tip)][t.component];
    return conv.at(frame, t.joint)[t.component];
  }
};

// Revision 2's history prediction: the last value plus w times the last change.
double weighted_prediction(double x1, double x2, double w) { return x1 + w * (x1 - x2); }

// Constant-velocity (revision 2: weighted) or last-frame prediction of a track from decoded frames.
double history_prediction(Segment& s, int f, const Track& t, bool velocity) {
  if (f == 0) return 0.0;
  const double x1 = s.slot(f - 1, t);
  if (!velocity || f < 2) return x1;
  const double x2 = s.slot(f - 2, t);
  return s.m.revision >= 2 ? weighted_prediction(x1, x2, s.m.velocity_weight) : velocity_prediction(x1, x2);
}

// Frame f's channel row with its decoded position channels (other values 0).
std::vector<double> position_row(const Segment& s, int f) {
  const TrackModel& m = s.m;
  std::vector<double> row(at(m.skeleton.channel_count()), 0.0);
  for (std::size_t p = 0; p < m.position_channels.size(); ++p) {
    row[at(m.position_channels[p])] = s.conv.positions[at(f) * m.position_channels.size() + p];
  }
  return row;
}

// World pose of frame f's nodes from `angles` (joints x 3, converted values)
// and the frame's decoded position channels.
FramePose frame_pose(const Segment& s, const std::vector<double>& row, const double* angles) {
  const int nodes = s.m.skeleton.node_count();
  FramePose pose{std::vector<Eigen::Matrix3d>(at(nodes), Eigen::Matrix3d::Identity()),
                 std::vector<Eigen::Vector3d>(at(nodes), Eigen::Vector3d::Zero())};
  pose_nodes(s.m, row.data(), angles, 0, nodes, &pose);
  return pose;
}

// d(link direction)/d(theta) and /d(phi), times the link length, at (theta, phi).
void direction_jacobian(const JointAngleSpec& spec, double r, const double* a, Eigen::Vector3d* dt,
                        Eigen::Vector3d* dp) {
  const double st = std::sin(a[0]), ct = std::cos(a[0]), sp = std::sin(a[1]), cp = std::cos(a[1]);
  const int p = spec.pole_axis;
  dt->setZero();
  dp->setZero();
  (*dt)[(p + 1) % 3] = r * ct * cp;
  (*dt)[(p + 2) % 3] = r * ct * sp;
  (*dt)[p] = -r * st;
  (*dp)[(p + 1) % 3] = -r * st * sp;
  (*dp)[(p + 2) % 3] = r * st * cp;
}

// The starting angles of frame f's IK: the frame's decoded values, with
// (theta, phi) of every swing-twist joint extrapolated from the decoded
// history and psi (decoded after the directions) the last frame's.
std::vector<double> ik_start(Segment& s, int f) {
  const TrackModel& m = s.m;
  const std::size_t joints = m.layout.joints.size();
  std::vector<double> angles(s.conv.at(f, 0), s.conv.at(f, 0) + 3 * joints);
  for (std::size_t j = 0; j < joints; ++j) {
    if (m.layout.joints[j].kind != AngleKind::kSwingTwist) continue;
    for (int c = 0; c < 2; ++c) {
      const double x1 = s.conv.at(f - 1, static_cast<int>(j))[c];
      const double x2 = f >= 2 ? s.conv.at(f - 2, static_cast<int>(j))[c] : x1;
      angles[3 * j + at(c)] = f < 2            ? x1
                              : m.revision < 2 ? velocity_prediction(x1, x2)
                                               : weighted_prediction(x1, x2, m.velocity_weight);
    }
    angles[3 * j + 2] = s.conv.at(f - 1, static_cast<int>(j))[2];
  }
  return angles;
}

// Revision 2: the same step over (theta, phi, psi) of every IK variable, with
// the Jacobian of the frame's forward kinematics (ikbp_jacobian.h). Returns 3
// predictions per variable.
std::vector<double> ik_prediction_v2(Segment& s, int f) {
  const TrackModel& m = s.m;
  std::vector<double> angles = ik_start(s, f);
  const std::vector<double> row = position_row(s, f);
  const FramePose pose = frame_pose(s, row, angles.data());
  const int n = static_cast<int>(3 * m.chain_vars.size());
  const int rows = static_cast<int>(3 * m.tips.size());
  std::vector<double> e(at(rows), 0.0);
  for (std::size_t k = 0; k < m.tips.size(); ++k) {
    for (int a = 0; a < 3; ++a) e[3 * k + at(a)] = s.tips[at(f)][k][a] - pose.position[at(m.tips[k])][a];
  }
  const std::vector<double> jac = tip_jacobian(m, row.data(), angles, pose);
  const std::vector<double> da =
      predict::damped_least_squares_step(jac, rows, n, e, std::vector<double>(at(n), 0.0), m.lambda);
  std::vector<double> pred(at(n));
  for (std::size_t k = 0; k < at(n); ++k) pred[k] = angles[3 * at(m.chain_vars[k / 3]) + k % 3] + da[k];
  return pred;
}

// IK prediction of every chain variable's (theta, phi) at frame f >= 1: the
// constant-velocity angles a(t-1) + v, corrected by the damped least-squares
// step that moves the tips, as forward kinematics of frame f's decoded values
// (positions, fallback joints, twists) and those angles places them, onto the
// decoded tips. With v the last decoded change, this is the paper's
// minimum-acceleration step da = v + J^T (J J^T + lambda^2 I)^-1 (dx - J v),
// with J v replaced by the exact forward kinematics of the extrapolation (so
// root translation, fallback joints and twists are not mistaken for chain motion).
std::vector<double> ik_prediction(Segment& s, int f) {
  const TrackModel& m = s.m;
  if (m.revision >= 2) return ik_prediction_v2(s, f);
  const std::vector<double> angles = ik_start(s, f);
  const std::vector<Eigen::Vector3d> pos = frame_pose(s, position_row(s, f), angles.data()).position;
  const int n = static_cast<int>(2 * m.chain_vars.size());
  const int rows = static_cast<int>(3 * m.tips.size());
  std::vector<double> jac(at(rows) * at(n), 0.0);
  std::vector<double> e(at(rows), 0.0);
  for (std::size_t k = 0; k < m.tips.size(); ++k) {
    for (int a = 0; a < 3; ++a) e[3 * k + at(a)] = s.tips[at(f)][k][a] - pos[at(m.tips[k])][a];
    for (int var : m.tip_path_vars[k]) {
      const int j = m.chain_vars[at(var)];
      const JointAngleSpec& spec = m.layout.joints[at(j)];
      Eigen::Vector3d dt;
      Eigen::Vector3d dp;
      direction_jacobian(spec, m.skeleton.nodes[at(spec.primary_child)].offset.norm(), &angles[3 * at(j)], &dt, &dp);
      for (int a = 0; a < 3; ++a) {
        jac[(3 * k + at(a)) * at(n) + 2 * at(var)] = dt[a];
        jac[(3 * k + at(a)) * at(n) + 2 * at(var) + 1] = dp[a];
      }
    }
  }
  const std::vector<double> da =
      predict::damped_least_squares_step(jac, rows, n, e, std::vector<double>(at(n), 0.0), m.lambda);
  std::vector<double> pred(at(n));
  for (std::size_t k = 0; k < m.chain_vars.size(); ++k) {
    pred[2 * k] = angles[3 * at(m.chain_vars[k])] + da[2 * k];
    pred[2 * k + 1] = angles[3 * at(m.chain_vars[k]) + 1] + da[2 * k + 1];
  }
  return pred;
}

// Points derived joint j (the last link of tip e) from its decoded position at
// the decoded tip; keeps the previous frame's direction when they coincide.
void derive_direction(Segment& s, int f, int j, int e) {
  double* a = s.conv.at(f, j);
  if (f > 0) {
    a[0] = s.conv.at(f - 1, j)[0];
    a[1] = s.conv.at(f - 1, j)[1];
  }
  const JointAngleSpec& spec = s.m.layout.joints[at(j)];
  const Eigen::Vector3d d = s.tips[at(f)][at(e)] - decoded_place(s.m, s.conv, f, spec.node, &s.places).position;
  if (d.norm() > 0) direction_angles(d.normalized(), spec.pole_axis, a[1], &a[0], &a[1]);
}

}  // namespace

std::vector<std::vector<Eigen::Vector3d>> run_ikbp_tips(const TrackModel& m, const std::vector<double>& steps,
                                                        int frames, ResidualIO& io) {
  std::vector<std::vector<Eigen::Vector3d>> tips(at(frames),
                                                 std::vector<Eigen::Vector3d>(m.tips.size(), Eigen::Vector3d::Zero()));
  auto contexts = std::make_unique<TrackContexts>();
  std::vector<int> prev_bucket(m.tracks.size(), 0);
  std::vector<std::size_t> tip_tracks;  // in track order
  for (std::size_t i = 0; i < m.tracks.size(); ++i) {
    if (m.tracks[i].kind == kTrackTip) tip_tracks.push_back(i);
  }
  for (int f = 0; f < frames; ++f) {
    int frame_bucket = 0;  // previous tip residual in this frame
    for (const std::size_t i : tip_tracks) {
      const Track& t = m.tracks[i];
      double pred = 0.0;
      if (f == 1) pred = tips[at(f - 1)][at(t.tip)][t.component];
      if (f > 1) {
        const double x1 = tips[at(f - 1)][at(t.tip)][t.component];
        const double x2 = tips[at(f - 2)][at(t.tip)][t.component];
        pred = m.revision >= 2 ? weighted_prediction(x1, x2, m.tip_velocity_weight) : velocity_prediction(x1, x2);
      }
      const std::int64_t r =
          io.residual(f, static_cast<int>(i), pred, steps[i], contexts->value[kTrackTip][prev_bucket[i]][frame_bucket]);
      tips[at(f)][at(t.tip)][t.component] = pred + static_cast<double>(r) * steps[i];
      prev_bucket[i] = entropy::residual_bucket(r);
      frame_bucket = prev_bucket[i];
    }
  }
  return tips;
}

Status run_ikbp_segment(const TrackModel& m, const std::vector<double>& steps, int frames, ResidualIO& io,
                        ConvertedClip* decoded) {
  decoded->layout = m.layout;
  decoded->frames = frames;
  decoded->angles.assign(at(frames) * m.layout.joints.size() * 3, 0.0);
  decoded->positions.assign(at(frames) * m.position_channels.size(), 0.0);
  Segment s{m, *decoded, run_ikbp_tips(m, steps, frames, io), std::vector<int>(m.tracks.size(), 0), PlaceCache{}};
  auto contexts = std::make_unique<TrackContexts>();
  std::vector<int> tip_of_last(m.layout.joints.size(), -1);
  for (std::size_t e = 0; e < m.last_link.size(); ++e) tip_of_last[at(m.last_link[e])] = static_cast<int>(e);
  io.places = &s.places;
  // The IK solve of a frame costs about (3 T)^2 x (chain angles) operations.
  const std::uint64_t frame_work =
      m.tracks.size() + std::uint64_t{9} * m.tips.size() * m.tips.size() * (2 * m.chain_vars.size() + 1);
  for (int f = 0; f < frames; ++f) {
    MOTION_RETURN_IF_ERROR(core::poll_interrupt(frame_work));
    int frame_bucket = 0;  // previous residual of the main stream in this frame
    std::vector<double> ik;
    for (std::size_t i = 0; i < m.tracks.size(); ++i) {
      const Track& t = m.tracks[i];
      if (static_cast<int>(i) == m.position_tracks) begin_places(m, *decoded, f, &s.places);
      if (t.kind == kTrackTip) continue;  // decoded above
      double pred = 0.0;
      if ((t.kind == kTrackChain || t.kind == kTrackFree) && t.component == 0) io.begin_joint(f, t.joint, *decoded);
      if (t.kind == kTrackPsi && m.derived[at(t.joint)]) derive_direction(s, f, t.joint, tip_of_last[at(t.joint)]);
      const bool fixed = !m.fixed.empty() && t.joint >= 0 && m.fixed[at(t.joint)];
      switch (fixed ? kTrackKinds : t.kind) {
        case kTrackKinds: pred = m.fixed_values[3 * at(t.joint) + at(t.component)]; break;  // revision 2
        case kTrackPsi:
          // Revision 2: the twists of the IK variables are IK-predicted too.
          if (m.revision >= 2 && f >= 1 && m.var_of_joint[at(t.joint)] >= 0) {
            if (ik.empty()) ik = ik_prediction(s, f);
            pred = ik[3 * at(m.var_of_joint[at(t.joint)]) + 2];
          } else {
            pred = history_prediction(s, f, t, false);
          }
          break;
        case kTrackChain:
          if (f >= 1) {
            if (ik.empty()) ik = ik_prediction(s, f);
            pred = ik[(m.revision >= 2 ? 3 : 2) * at(m.var_of_joint[at(t.joint)]) + at(t.component)];
          }
          break;
        default: pred = history_prediction(s, f, t, true); break;
      }
      entropy::ResidualModel& model = contexts->value[t.kind][s.prev_bucket[i]][frame_bucket];
      const std::int64_t r = io.residual(f, static_cast<int>(i), pred, steps[i], model);
      s.slot(f, t) = pred + static_cast<double>(r) * steps[i];
      if (t.joint >= 0 && m.last_track[at(t.joint)] == static_cast<int>(i)) s.places.final_joint[at(t.joint)] = 1;
      s.prev_bucket[i] = entropy::residual_bucket(r);
      frame_bucket = s.prev_bucket[i];
    }
  }
  io.places = nullptr;
  return Status();
}

}  // namespace motion::codecs
