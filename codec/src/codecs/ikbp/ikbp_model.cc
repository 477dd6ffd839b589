#include "codecs/ikbp/ikbp_model.h"

#include <algorithm>

#include "codecs/ikbp/ikbp_model_v2.h"
#include "quant/step_hierarchy.h"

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

// Whether no node below `n` has more than one child.
bool unbranched_below(const Skeleton& sk, int n) {
  for (int c : sk.nodes[at(n)].children) {
    if (sk.nodes[at(c)].children.size() > 1 || !unbranched_below(sk, c)) return false;
  }
  return true;
}

// Revision 2: the chain end of end effector e. Its nearest ancestor a with
// more than one child when a is a hand: not a root, nothing below it branches
// again, and what hangs below it is shorter than the link that reaches it
// (CMU's fingers and thumb; not Bandai's chest, whose children are the arms
// and the neck). Else tip_of(e).
int chain_end(const Skeleton& sk, const std::vector<double>& reach, int e) {
  for (int a = sk.nodes[at(e)].parent; a >= 0; a = sk.nodes[at(a)].parent) {
    const Node& n = sk.nodes[at(a)];
    if (n.children.size() < 2) continue;
    const bool hand = n.parent >= 0 && unbranched_below(sk, a) && reach[at(a)] < n.offset.norm();
    return hand ? a : tip_of(sk, e);
  }
  return tip_of(sk, e);
}

// Per node: one past its last descendant (nodes are in depth-first order).
std::vector<int> subtree_ends(const Skeleton& sk) {
  std::vector<int> end(at(sk.node_count()));
  for (int i = sk.node_count() - 1; i >= 0; --i) {
    end[at(i)] = i + 1;
    for (int c : sk.nodes[at(i)].children) end[at(i)] = std::max(end[at(i)], end[at(c)]);
  }
  return end;
}

// Both revisions' model; `v2` null for revision 1.
TrackModel build_model(const Skeleton& sk, const AngleLayout& layout, PositionRule rule, double lambda,
                       const IkbpParams* v2);

}  // namespace

TrackModel make_ikbp_model(const Skeleton& sk, const AngleLayout& layout, PositionRule rule, double lambda) {
  return build_model(sk, layout, rule, lambda, nullptr);
}

TrackModel make_ikbp_model_v2(const Skeleton& sk, const IkbpParams& p, PositionRule rule, double lambda) {
  TrackModel m = build_model(sk, p.layout, rule, lambda, &p);
  m.revision = 2;
  m.velocity_weight = p.settings.velocity_weight;
  m.tip_velocity_weight = p.settings.tip_velocity_weight;
  m.subtree_end = subtree_ends(sk);
  m.fixed = p.fixed;
  m.fixed_values.assign(3 * p.fixed.size(), 0.0);
  std::size_t k = 0;
  for (std::size_t j = 0; j < p.fixed.size(); ++j) {
    for (std::size_t c = 0; c < 3 && p.fixed[j]; ++c) m.fixed_values[3 * j + c] = p.values[k++];
  }
  return m;
}

Status check_ikbp_tips(const TrackModel& model) {
  if (model.tips.size() <= kMaxIkbpTips) return Status();
  return Status(ErrorCode::kLimit, "IKBP: the skeleton has " + std::to_string(model.tips.size()) +
                                       " end effectors, more than the " + std::to_string(kMaxIkbpTips) +
                                       " its inverse kinematics solves for (its cost per frame grows as their cube)");
}

namespace {

TrackModel build_model(const Skeleton& sk, const AngleLayout& layout, PositionRule rule, double lambda,
                       const IkbpParams* v2) {
  TrackModel m = make_track_base(sk, layout, rule);
  m.lambda = lambda;
  const std::size_t joints = layout.joints.size();
  // Tips and the joint whose link reaches each.
  std::vector<std::vector<int>> paths;
  const std::vector<double> reach = node_reaches(sk);
  for (int e : sk.end_effectors()) {
    const int tip = v2 ? chain_end(sk, reach, e) : tip_of(sk, e);
    const int last = sk.nodes[at(tip)].parent;
    if (last < 0) continue;
    const int jl = m.joint_of_node[at(last)];
    if (jl < 0 || !linked_to(layout, jl, tip) || m.derived[at(jl)]) continue;
    m.tips.push_back(tip);
    m.last_link.push_back(jl);
    m.derived[at(jl)] = true;
    paths.push_back(sk.chain_to(tip));
  }
  // IK variables: swing-twist joints whose primary link (revision 1) or whose
  // rotation (revision 2) lies on a tip's path.
  std::vector<bool> is_var(joints, false);
  for (const std::vector<int>& path : paths) {
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const int j = m.joint_of_node[at(path[i])];
      if (j < 0 || (v2 && v2->fixed[at(j)])) continue;
      // Revision 2: every swing-twist joint whose rotation moves the tip.
      if (v2 ? layout.joints[at(j)].kind == AngleKind::kSwingTwist : linked_to(layout, j, path[i + 1]))
        is_var[at(j)] = true;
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
      if (j >= 0 && m.var_of_joint[at(j)] >= 0 && (v2 || linked_to(layout, j, path[i + 1])))
        vars.push_back(m.var_of_joint[at(j)]);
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

}  // namespace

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
