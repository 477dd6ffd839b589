#include "codecs/ikbp/ikbp_model.h"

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

Status check_ikbp_tips(const TrackModel& model) {
  if (model.tips.size() <= kMaxIkbpTips) return Status();
  return Status(ErrorCode::kLimit, "IKBP: the skeleton has " + std::to_string(model.tips.size()) +
                                       " end effectors, more than the " + std::to_string(kMaxIkbpTips) +
                                       " its inverse kinematics solves for (its cost per frame grows as their cube)");
}

TrackModel make_ikbp_model(const Skeleton& sk, const AngleLayout& layout, PositionRule rule, double lambda) {
  TrackModel m = make_track_base(sk, layout, rule);
  m.lambda = lambda;
  const std::size_t joints = layout.joints.size();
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
  // Tracks, in coding order, after the position channels'.
  for (std::size_t j = 0; j < joints; ++j) {
    const JointAngleSpec& s = layout.joints[j];
    if (s.kind != AngleKind::kEuler) continue;
    for (int c = 0; c < s.rotation_channels && c < 3; ++c)
      m.tracks.push_back({kTrackEuler, static_cast<int>(j), c, -1, -1});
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
  finish_tracks(&m);
  return m;
}

std::vector<std::uint8_t> write_ikbp_params(const TrackModel& m, const std::vector<int>& exponents) {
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

}  // namespace motion::codecs
