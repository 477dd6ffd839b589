#include "codecs/ikbp_shared.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "codecs/channel_coding_shared.h"
#include "entropy/residual_decoder.h"
#include "codecs/step_hierarchy.h"
#include "motion/kinematics.h"
#include "predict/ik_predictor.h"
#include "stream/byte_reader.h"
#include "stream/byte_writer.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

// The tip of end effector e: its first End Site with a non-zero OFFSET, else e itself.
int tip_of(const Skeleton& sk, int e) {
  for (int c : sk.nodes[at(e)].children) {
    if (sk.nodes[at(c)].is_end_site && sk.nodes[at(c)].offset.norm() > 0) return c;
  }
  return e;
}

bool linked_to(const AngleLayout& layout, int joint, int child) {
  const JointAngleSpec& s = layout.joints[at(joint)];
  return s.kind == AngleKind::kSwingTwist && s.primary_child == child;
}

}  // namespace

IkbpModel make_ikbp_model(const Skeleton& sk, const AngleLayout& layout, PositionRule rule, double lambda) {
  IkbpModel m;
  m.skeleton = sk;
  m.layout = layout;
  m.rule = rule;
  m.lambda = lambda;
  m.joint_of_node.assign(at(sk.node_count()), -1);
  for (std::size_t k = 0; k < layout.joints.size(); ++k) m.joint_of_node[at(layout.joints[k].node)] = static_cast<int>(k);
  for (const Node& n : sk.nodes) {
    for (std::size_t i = 0; i < n.channels.size(); ++i) {
      if (is_position(n.channels[i])) m.position_channels.push_back(n.first_channel + static_cast<int>(i));
    }
  }
  const std::size_t joints = layout.joints.size();
  m.derived.assign(joints, false);
  m.var_of_joint.assign(joints, -1);
  // Tips and the joint whose link reaches each.
  std::vector<std::vector<int>> paths;
  for (int e : sk.end_effectors()) {
    const int tip = tip_of(sk, e);
    const int last = tip == e ? sk.nodes[at(e)].parent : e;
    if (last < 0) continue;
    const int jl = m.joint_of_node[at(last)];
    if (jl < 0 || !linked_to(layout, jl, tip) || m.derived[at(jl)]) continue;
    m.tips.push_back(tip);
    m.last_link.push_back(jl);
    m.derived[at(jl)] = true;
    paths.push_back(sk.chain_to(tip));
  }
  // IK variables: swing-twist joints whose primary link lies on a tip's path.
  std::vector<bool> is_var(joints, false);
  for (const std::vector<int>& path : paths) {
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const int j = m.joint_of_node[at(path[i])];
      if (j >= 0 && linked_to(layout, j, path[i + 1])) is_var[at(j)] = true;
    }
  }
  for (std::size_t j = 0; j < joints; ++j) {
    if (!is_var[j]) continue;
    m.var_of_joint[j] = static_cast<int>(m.chain_vars.size());
    m.chain_vars.push_back(static_cast<int>(j));
  }
  for (const std::vector<int>& path : paths) {
    std::vector<int> vars;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const int j = m.joint_of_node[at(path[i])];
      if (j >= 0 && linked_to(layout, j, path[i + 1])) vars.push_back(m.var_of_joint[at(j)]);
    }
    m.tip_path_vars.push_back(vars);
  }
  // Tracks, in coding order.
  for (std::size_t p = 0; p < m.position_channels.size(); ++p) m.tracks.push_back({kTrackPosition, -1, 0, static_cast<int>(p), -1});
  for (std::size_t j = 0; j < joints; ++j) {
    const JointAngleSpec& s = layout.joints[j];
    if (s.kind != AngleKind::kEuler) continue;
    for (int c = 0; c < s.rotation_channels && c < 3; ++c) m.tracks.push_back({kTrackEuler, static_cast<int>(j), c, -1, -1});
  }
  for (std::size_t t = 0; t < m.tips.size(); ++t) {
    for (int a = 0; a < 3; ++a) m.tracks.push_back({kTrackTip, -1, a, -1, static_cast<int>(t)});
  }
  // Swing-twist joints in node order (parents first): (theta, phi) unless
  // derived from a tip, then psi, coded against the decoded direction.
  for (std::size_t j = 0; j < joints; ++j) {
    if (layout.joints[j].kind != AngleKind::kSwingTwist) continue;
    if (!m.derived[j]) {
      const int kind = is_var[j] ? kTrackChain : kTrackFree;
      for (int c = 0; c < 2; ++c) m.tracks.push_back({kind, static_cast<int>(j), c, -1, -1});
    }
    m.tracks.push_back({kTrackPsi, static_cast<int>(j), 2, -1, -1});
  }
  m.position_tracks = static_cast<int>(m.position_channels.size());
  m.last_track.assign(joints, -1);
  for (std::size_t i = 0; i < m.tracks.size(); ++i) {
    if (m.tracks[i].joint >= 0) m.last_track[at(m.tracks[i].joint)] = static_cast<int>(i);
  }
  for (int n = 0; n < sk.node_count(); ++n) m.chains.push_back(sk.chain_to(n));
  return m;
}

std::vector<int> ikbp_default_exponents(const IkbpModel& m, double shell) {
  const Skeleton& sk = m.skeleton;
  const std::vector<double> reach = node_reaches(sk);
  const double ref = reference_arm(sk, reach);
  std::vector<int> e;
  for (const IkbpTrack& t : m.tracks) {
    const JointAngleSpec* s = t.joint >= 0 ? &m.layout.joints[at(t.joint)] : nullptr;
    switch (t.kind) {
      case kTrackPosition: e.push_back(0); break;
      case kTrackTip: e.push_back(-4); break;  // tips finer than the base
      case kTrackEuler: e.push_back(step_exponent(ref, std::max(reach[at(s->node)], shell))); break;
      case kTrackPsi: {
        double arm = shell;
        const Node& n = sk.nodes[at(s->node)];
        for (int c : n.children) {
          const Eigen::Vector3d o = sk.nodes[at(c)].offset;
          arm = std::max(arm, (o - o.dot(s->u0) * s->u0).norm() + 0.25 * reach[at(c)]);
        }
        e.push_back(step_exponent(ref, arm));
        break;
      }
      default: e.push_back(step_exponent(ref, sk.nodes[at(s->primary_child)].offset.norm())); break;
    }
  }
  return e;
}

Status check_rotation_channels(const Skeleton& sk, const char* codec) {
  for (const Node& n : sk.nodes) {
    const auto rotations = std::count_if(n.channels.begin(), n.channels.end(), [](Channel c) { return is_rotation(c); });
    if (rotations > 3) {
      return Status(ErrorCode::kUnsupported, "joint '" + n.name + "' has " + std::to_string(rotations) +
                                                 " rotation channels; " + codec + " codes at most 3 (use --codec spblf)");
    }
  }
  return Status();
}

std::vector<int> track_owners(const IkbpModel& m) {
  std::vector<int> owners;
  for (const IkbpTrack& t : m.tracks) {
    int owner = 0;
    if (t.kind == kTrackTip) {
      owner = m.tips[at(t.tip)];
    } else if (t.kind == kTrackPosition) {
      const int channel = m.position_channels[at(t.position)];
      for (const Node& n : m.skeleton.nodes) {
        if (channel >= n.first_channel && channel < n.first_channel + static_cast<int>(n.channels.size())) {
          owner = static_cast<int>(&n - m.skeleton.nodes.data());
        }
      }
    } else {
      owner = m.layout.joints[at(t.joint)].node;
    }
    owners.push_back(owner);
  }
  return owners;
}

std::vector<double> ikbp_steps(const IkbpModel& m, double base, const std::vector<int>& exponents) {
  const double ref = reference_arm(m.skeleton, node_reaches(m.skeleton));
  const double radians = std::numbers::pi / 180.0;
  std::vector<double> steps(m.tracks.size());
  for (std::size_t i = 0; i < m.tracks.size(); ++i) {
    const int k = m.tracks[i].kind;
    double unit = base;                                                   // file units, degrees
    if (k == kTrackPsi || k == kTrackChain || k == kTrackFree) unit = base * radians;
    if (k == kTrackTip) unit = base * radians * ref;                      // the position error of a base-step rotation at the reference arm
    steps[i] = unit * std::exp2(exponents[i] / 4.0);
  }
  return steps;
}

void write_angle_layout(stream::ByteWriter& w, const AngleLayout& layout) {
  w.varint(layout.joints.size());
  for (const JointAngleSpec& s : layout.joints) {
    w.u8(static_cast<std::uint8_t>(s.kind));
    w.varint(static_cast<std::uint64_t>(s.primary_child + 1));
    w.u8(static_cast<std::uint8_t>(s.pole_axis));
  }
}

void write_exponents(stream::ByteWriter& w, const std::vector<int>& exponents) {
  w.varint(exponents.size());
  for (int e : exponents) w.u8(static_cast<std::uint8_t>(static_cast<std::int8_t>(std::clamp(e, -127, 127))));
}

Status read_angle_layout(const Skeleton& sk, stream::ByteReader& r, AngleLayout* layout) {
  auto bad = [](const std::string& what) { return Status(ErrorCode::kCorrupt, "angle layout: " + what); };
  const std::uint64_t joints = r.varint();
  if (!r.ok() || joints != static_cast<std::uint64_t>(sk.joint_count())) return bad("joint count does not match the skeleton");
  layout->joints.clear();
  for (int i = 0; i < sk.node_count(); ++i) {
    const Node& n = sk.nodes[at(i)];
    if (n.is_end_site) continue;
    JointAngleSpec s;
    s.node = i;
    const std::uint8_t kind = r.u8();
    const std::uint64_t child = r.varint();
    s.pole_axis = r.u8();
    if (!r.ok()) return bad(r.status().message());
    bool seen[3] = {false, false, false};
    bool distinct = true;
    for (Channel c : n.channels) {
      if (!is_rotation(c)) continue;
      const int a = channel_axis(c);
      distinct = distinct && !seen[a];
      seen[a] = true;
      ++s.rotation_channels;
    }
    if (kind > 1 || s.pole_axis > 2) return bad("joint " + n.name + ": bad kind or pole");
    if (s.rotation_channels > 3) return bad("joint " + n.name + ": more than 3 rotation channels");
    s.kind = static_cast<AngleKind>(kind);
    if (s.kind == AngleKind::kSwingTwist) {
      const bool in_range = child >= 1 && child <= static_cast<std::uint64_t>(sk.node_count());
      s.primary_child = in_range ? static_cast<int>(child) - 1 : -1;
      const bool is_child = in_range && std::find(n.children.begin(), n.children.end(), s.primary_child) != n.children.end();
      if (!is_child || s.rotation_channels != 3 || !distinct || !(sk.nodes[at(s.primary_child)].offset.norm() > 0)) {
        return bad("joint " + n.name + ": not a valid swing-twist joint");
      }
      s.u0 = sk.nodes[at(s.primary_child)].offset.normalized();
    }
    layout->joints.push_back(s);
  }
  return Status();
}

Status read_exponents(stream::ByteReader& r, std::vector<int>* exponents) {
  const std::uint64_t count = r.count(r.remaining(), "track count");
  exponents->clear();
  for (std::uint64_t i = 0; i < count; ++i) exponents->push_back(static_cast<std::int8_t>(r.u8()));
  return r.ok() ? Status() : r.status();
}

std::vector<std::uint8_t> write_ikbp_params(const IkbpModel& m, const std::vector<int>& exponents) {
  stream::ByteWriter w;
  write_angle_layout(w, m.layout);
  write_exponents(w, exponents);
  return w.take();
}

Status read_ikbp_params(const stream::StreamHeader& h, AngleLayout* layout, std::vector<int>* exponents) {
  stream::ByteReader r = stream::params_reader(h);
  Status st = read_angle_layout(h.skeleton, r, layout);
  if (st.ok()) st = read_exponents(r, exponents);
  if (!st.ok()) return stream::params_error(h, "IKBP", st.message());
  return Status();
}

std::vector<std::vector<Eigen::Vector3d>> decode_ikbp_tip_stream(const IkbpModel& m, const std::vector<double>& steps,
                                                                  int frames, entropy::RangeDecoder& rc) {
  std::vector<std::vector<Eigen::Vector3d>> tips(at(frames), std::vector<Eigen::Vector3d>(m.tips.size()));
  auto models = std::make_unique<IkbpModels>();
  std::vector<int> prev_bucket(m.tracks.size(), 0);
  for (int f = 0; f < frames; ++f) {
    int fb = 0;
    for (std::size_t i = 0; i < m.tracks.size(); ++i) {
      const IkbpTrack& t = m.tracks[i];
      if (t.kind != kTrackTip) continue;
      double pred = 0.0;
      if (f == 1) pred = tips[at(f - 1)][at(t.tip)][t.component];
      if (f > 1) pred = velocity_prediction(tips[at(f - 1)][at(t.tip)][t.component], tips[at(f - 2)][at(t.tip)][t.component]);
      const std::int64_t r = entropy::decode_residual(rc, models->value[kTrackTip][prev_bucket[i]][fb]);
      tips[at(f)][at(t.tip)][t.component] = pred + static_cast<double>(r) * steps[i];
      prev_bucket[i] = entropy::residual_bucket(r);
      fb = prev_bucket[i];
    }
  }
  return tips;
}

namespace {

// A frame row holding only the frame's decoded position channels.
std::vector<double> position_row(const IkbpModel& m, const ConvertedClip& decoded, int f) {
  std::vector<double> row(at(m.skeleton.channel_count()), 0.0);
  for (std::size_t p = 0; p < m.position_channels.size(); ++p) {
    row[at(m.position_channels[p])] = decoded.positions[at(f) * m.position_channels.size() + p];
  }
  return row;
}

}  // namespace

Eigen::Vector3d decoded_translation(const IkbpModel& m, const ConvertedClip& decoded, int f, int node) {
  return local_translation(m.skeleton.nodes[at(node)], position_row(m, decoded, f).data(), m.rule);
}

DecodedPlace decoded_place(const IkbpModel& m, const ConvertedClip& decoded, int f, int node, PlaceCache* cache) {
  const Skeleton& sk = m.skeleton;
  if (cache && cache->frame != f) cache = nullptr;
  const std::vector<double> own_row = cache ? std::vector<double>() : position_row(m, decoded, f);
  const double* row = cache ? cache->row.data() : own_row.data();
  const std::vector<int>& chain = m.chains[at(node)];
  DecodedPlace place;
  Eigen::Matrix3d w = Eigen::Matrix3d::Identity();
  std::size_t start = 0;
  for (std::size_t i = chain.size() - 1; cache && i-- > 0;) {
    if (!cache->known[at(chain[i])]) continue;
    place.position = cache->position[at(chain[i])];
    w = cache->rotation[at(chain[i])];
    start = i + 1;
    break;
  }
  for (std::size_t i = start; i < chain.size(); ++i) {
    const Node& n = sk.nodes[at(chain[i])];
    const Eigen::Vector3d t = local_translation(n, row, m.rule);
    place.position = i == 0 ? t : Eigen::Vector3d(place.position + w * t);
    if (i + 1 == chain.size()) break;
    const int j = m.joint_of_node[at(chain[i])];
    if (j >= 0) w = rebuild_joint_rotation(n, m.layout.joints[at(j)], w, decoded.at(f, j));
    if (cache && j >= 0 && cache->final_joint[at(j)]) {
      cache->known[at(chain[i])] = 1;
      cache->position[at(chain[i])] = place.position;
      cache->rotation[at(chain[i])] = w;
    }
  }
  place.parent_rotation = w;
  return place;
}

namespace {

// Frame f's position channels are all decoded: entries of frame f may be kept from now on.
void begin_places(const IkbpModel& m, const ConvertedClip& decoded, int f, PlaceCache* cache) {
  const std::size_t nodes = at(m.skeleton.node_count());
  cache->frame = f;
  cache->row = position_row(m, decoded, f);
  cache->known.assign(nodes, 0);
  cache->position.resize(nodes);
  cache->rotation.resize(nodes);
  cache->final_joint.assign(m.layout.joints.size(), 0);
  for (std::size_t j = 0; j < m.last_track.size(); ++j) cache->final_joint[j] = m.last_track[j] < 0 ? 1 : 0;
}

}  // namespace

bool aim_link(const JointAngleSpec& spec, const Eigen::Vector3d& from, const Eigen::Vector3d& t,
              const std::vector<Transform>& world, double prev_phi, double* theta, double* phi) {
  if (!(t.norm() > 0) || t.normalized().cross(spec.u0).norm() > 0.05) return false;
  const Eigen::Vector3d to = world[at(spec.primary_child)].translation - from;
  if (!(to.norm() > 0)) return false;
  const Eigen::Vector3d d = to.normalized() + world[at(spec.node)].rotation * (spec.u0 - t.normalized());
  if (!(d.norm() > 0)) return false;
  direction_angles(d.normalized(), spec.pole_axis, prev_phi, theta, phi);
  return true;
}

std::uint32_t converted_checksum(const ConvertedClip& c) {
  return values_checksum(c.angles.data(), static_cast<int>(c.angles.size()), 1, 1) ^
         (values_checksum(c.positions.data(), static_cast<int>(c.positions.size()), 1, 1) * 0x9E3779B1u);
}


namespace {

// The decoded state of the segment.
struct Segment {
  const IkbpModel& m;
  ConvertedClip& conv;
  std::vector<std::vector<Eigen::Vector3d>> tips;  // per frame
  std::vector<int> prev_bucket;
  PlaceCache places;

  double& slot(int frame, const IkbpTrack& t) {
    if (t.kind == kTrackPosition) return conv.positions[at(frame) * m.position_channels.size() + at(t.position)];
    if (t.kind == kTrackTip) return tips[at(frame)][at(t.tip)][t.component];
    return conv.at(frame, t.joint)[t.component];
  }
};

// Constant-velocity or last-frame prediction of a track from decoded frames.
double history_prediction(Segment& s, int f, const IkbpTrack& t, bool velocity) {
  if (f == 0) return 0.0;
  const double x1 = s.slot(f - 1, t);
  return velocity && f > 1 ? velocity_prediction(x1, s.slot(f - 2, t)) : x1;
}

// World positions of frame f's nodes from `angles` (joints x 3, converted
// values) and the frame's decoded position channels.
std::vector<Eigen::Vector3d> frame_positions(const Segment& s, int f, const double* angles) {
  const IkbpModel& m = s.m;
  const Skeleton& sk = m.skeleton;
  std::vector<double> row(at(sk.channel_count()), 0.0);
  for (std::size_t p = 0; p < m.position_channels.size(); ++p) {
    row[at(m.position_channels[p])] = s.conv.positions[at(f) * m.position_channels.size() + p];
  }
  std::vector<Eigen::Matrix3d> w(at(sk.node_count()), Eigen::Matrix3d::Identity());
  std::vector<Eigen::Vector3d> pos(at(sk.node_count()), Eigen::Vector3d::Zero());
  for (int i = 0; i < sk.node_count(); ++i) {
    const Node& node = sk.nodes[at(i)];
    const Eigen::Matrix3d wp = node.parent < 0 ? Eigen::Matrix3d::Identity() : w[at(node.parent)];
    const Eigen::Vector3d t = local_translation(node, row.data(), m.rule);
    pos[at(i)] = node.parent < 0 ? t : Eigen::Vector3d(pos[at(node.parent)] + wp * t);
    const int j = m.joint_of_node[at(i)];
    if (j < 0) {
      w[at(i)] = wp;
      continue;
    }
    w[at(i)] = rebuild_joint_rotation(node, m.layout.joints[at(j)], wp, angles + 3 * at(j));
  }
  return pos;
}

// d(link direction)/d(theta) and /d(phi), times the link length, at (theta, phi).
void direction_jacobian(const JointAngleSpec& spec, double r, const double* a, Eigen::Vector3d* dt, Eigen::Vector3d* dp) {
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

// IK prediction of every chain variable's (theta, phi) at frame f >= 1: the
// constant-velocity angles a(t-1) + v, corrected by the damped least-squares
// step that moves the tips, as forward kinematics of frame f's decoded values
// (positions, fallback joints, twists) and those angles places them, onto the
// decoded tips. With v the last decoded change, this is the paper's
// minimum-acceleration step da = v + J^T (J J^T + lambda^2 I)^-1 (dx - J v),
// with J v replaced by the exact forward kinematics of the extrapolation (so
// root translation, fallback joints and twists are not mistaken for chain motion).
std::vector<double> ik_prediction(Segment& s, int f) {
  const IkbpModel& m = s.m;
  const std::size_t joints = m.layout.joints.size();
  std::vector<double> angles(s.conv.at(f, 0), s.conv.at(f, 0) + 3 * joints);
  for (std::size_t j = 0; j < joints; ++j) {
    if (m.layout.joints[j].kind != AngleKind::kSwingTwist) continue;
    for (int c = 0; c < 2; ++c) {
      const double x1 = s.conv.at(f - 1, static_cast<int>(j))[c];
      angles[3 * j + at(c)] = f >= 2 ? velocity_prediction(x1, s.conv.at(f - 2, static_cast<int>(j))[c]) : x1;
    }
    angles[3 * j + 2] = s.conv.at(f - 1, static_cast<int>(j))[2];  // psi is decoded after the directions
  }
  const std::vector<Eigen::Vector3d> pos = frame_positions(s, f, angles.data());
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
  const std::vector<double> da = predict::damped_least_squares_step(jac, rows, n, e, std::vector<double>(at(n), 0.0), m.lambda);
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

Status run_ikbp_segment(const IkbpModel& m, const std::vector<double>& steps, int frames, ResidualIO& io,
                        ConvertedClip* decoded) {
  decoded->layout = m.layout;
  decoded->frames = frames;
  decoded->angles.assign(at(frames) * m.layout.joints.size() * 3, 0.0);
  decoded->positions.assign(at(frames) * m.position_channels.size(), 0.0);
  Segment s{m, *decoded, std::vector<std::vector<Eigen::Vector3d>>(at(frames), std::vector<Eigen::Vector3d>(m.tips.size(), Eigen::Vector3d::Zero())),
            std::vector<int>(m.tracks.size(), 0), PlaceCache{}};
  auto models = std::make_unique<IkbpModels>();
  std::vector<int> tip_of_last(m.layout.joints.size(), -1);
  for (std::size_t e = 0; e < m.last_link.size(); ++e) tip_of_last[at(m.last_link[e])] = static_cast<int>(e);
  io.places = &s.places;
  for (int f = 0; f < frames; ++f) {
    int frame_bucket[2] = {0, 0};  // previous residual in this frame: [0] main stream, [1] tip stream
    std::vector<double> ik;
    for (std::size_t i = 0; i < m.tracks.size(); ++i) {
      const IkbpTrack& t = m.tracks[i];
      if (static_cast<int>(i) == m.position_tracks) begin_places(m, *decoded, f, &s.places);
      double pred = 0.0;
      if ((t.kind == kTrackChain || t.kind == kTrackFree) && t.component == 0) io.begin_joint(f, t.joint, *decoded);
      if (t.kind == kTrackPsi && m.derived[at(t.joint)]) derive_direction(s, f, t.joint, tip_of_last[at(t.joint)]);
      switch (t.kind) {
        case kTrackPsi: pred = history_prediction(s, f, t, false); break;
        case kTrackTip: pred = history_prediction(s, f, t, true); break;
        case kTrackChain:
          if (f >= 1) {
            if (ik.empty()) ik = ik_prediction(s, f);
            pred = ik[2 * at(m.var_of_joint[at(t.joint)]) + at(t.component)];
          }
          break;
        default: pred = history_prediction(s, f, t, true); break;
      }
      int& fb = frame_bucket[t.kind == kTrackTip ? 1 : 0];
      entropy::ResidualModel& model = models->value[t.kind][s.prev_bucket[i]][fb];
      const std::int64_t r = io.residual(f, static_cast<int>(i), pred, steps[i], model);
      s.slot(f, t) = pred + static_cast<double>(r) * steps[i];
      if (t.joint >= 0 && m.last_track[at(t.joint)] == static_cast<int>(i)) s.places.final_joint[at(t.joint)] = 1;
      s.prev_bucket[i] = entropy::residual_bucket(r);
      fb = s.prev_bucket[i];
    }
  }
  io.places = nullptr;
  return Status();
}

}  // namespace motion::codecs
