#include "codecs/ikbp/ikbp_model_v2.h"

#include <algorithm>
#include <cmath>

#include "codecs/ikbp/ikbp_model.h"
#include "motion/kinematics.h"
#include "quant/step_hierarchy.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

constexpr std::uint8_t kRevision2 = 2;

bool has_position_channels(const Node& n) {
  return std::any_of(n.channels.begin(), n.channels.end(), [](Channel c) { return is_position(c); });
}

}  // namespace

void find_fixed_joints(const ConvertedClip& c, IkbpParams* p) {
  const std::size_t joints = c.layout.joints.size();
  p->fixed.assign(joints, c.frames > 0);
  for (int f = 1; f < c.frames; ++f) {
    for (std::size_t j = 0; j < joints; ++j) {
      const double* a = c.at(f, static_cast<int>(j));
      const double* b = c.at(0, static_cast<int>(j));
      if (a[0] != b[0] || a[1] != b[1] || a[2] != b[2]) p->fixed[j] = false;
    }
  }
  p->values.clear();
  for (std::size_t j = 0; j < joints; ++j) {
    if (p->fixed[j]) p->values.insert(p->values.end(), c.at(0, static_cast<int>(j)), c.at(0, static_cast<int>(j)) + 3);
  }
}

std::vector<int> ikbp_v2_exponents(const TrackModel& m, const Clip& clip, double shell) {
  std::vector<int> e = default_track_exponents(m, shell);
  const Skeleton& sk = m.skeleton;
  const std::vector<double> reach = node_reaches(sk);
  const double ref = reference_arm(sk, reach);
  // Per layout joint: the longest translation of its primary child, and the
  // longest off-axis arm of its children, over the clip's frames.
  std::vector<double> link(m.layout.joints.size(), 0.0);
  std::vector<double> arm(m.layout.joints.size(), 0.0);
  for (std::size_t j = 0; j < m.layout.joints.size(); ++j) {
    const JointAngleSpec& s = m.layout.joints[j];
    if (s.kind != AngleKind::kSwingTwist) continue;
    for (int c : sk.nodes[at(s.node)].children) {
      const Node& child = sk.nodes[at(c)];
      if (!has_position_channels(child)) continue;
      for (int f = 0; f < clip.frames; ++f) {
        const Eigen::Vector3d t = local_translation(child, clip.frame(f), clip.position_rule);
        if (c == s.primary_child) link[j] = std::max(link[j], t.norm());
        arm[j] = std::max(arm[j], (t - t.dot(s.u0) * s.u0).norm() + 0.25 * reach[at(c)]);
      }
    }
  }
  for (std::size_t i = 0; i < m.tracks.size(); ++i) {
    const Track& t = m.tracks[i];
    const bool angle = t.kind == kTrackChain || t.kind == kTrackFree || t.kind == kTrackPsi;
    if (!angle) continue;
    const std::size_t j = at(t.joint);
    const double lever = t.kind == kTrackPsi ? arm[j] : link[j];
    if (lever > 0) e[i] = std::min(e[i], step_exponent(ref, lever));
  }
  return e;
}

std::vector<std::uint8_t> write_ikbp_params_v2(const IkbpParams& p) {
  stream::ByteWriter w;
  w.u8(kRevision2);
  w.f64(p.settings.velocity_weight);
  w.f64(p.settings.tip_velocity_weight);
  w.varint(p.fixed.size());
  for (bool b : p.fixed) w.u8(b ? 1 : 0);
  for (double v : p.values) w.f64(v);
  write_angle_layout(w, p.layout);
  write_exponents(w, p.exponents);
  return w.take();
}

Status read_ikbp_params_any(const stream::StreamHeader& h, IkbpParams* p) {
  if (h.version < 2) return read_ikbp_params(h, &p->layout, &p->exponents);
  stream::ByteReader r = stream::params_reader(h);
  const std::uint8_t revision = r.u8();
  p->settings.revision = revision;
  p->settings.velocity_weight = r.f64();
  p->settings.tip_velocity_weight = r.f64();
  const std::uint64_t joints = r.count(r.remaining(), "joint count");
  p->fixed.clear();
  for (std::uint64_t j = 0; j < joints && r.ok(); ++j) p->fixed.push_back(r.u8() != 0);
  p->values.clear();
  for (std::size_t j = 0; j < p->fixed.size() && r.ok(); ++j) {
    for (int k = 0; k < 3 && p->fixed[j]; ++k) p->values.push_back(r.f64());
  }
  if (!r.ok()) return stream::params_error(h, "IKBP", r.status().message());
  if (revision != kRevision2) return stream::params_error(h, "IKBP", "unknown revision " + std::to_string(revision));
  for (double w : {p->settings.velocity_weight, p->settings.tip_velocity_weight}) {
    if (!(w >= 0.0 && w <= 1.0)) return stream::params_error(h, "IKBP", "a velocity weight outside 0..1");
  }
  for (double v : p->values) {
    if (!std::isfinite(v)) return stream::params_error(h, "IKBP", "a fixed joint's value is not finite");
  }
  Status st = read_angle_layout(h.skeleton, r, &p->layout);
  if (st.ok()) st = read_exponents(r, &p->exponents);
  if (!st.ok()) return stream::params_error(h, "IKBP", st.message());
  if (p->fixed.size() != p->layout.joints.size()) {
    return stream::params_error(h, "IKBP",
                                std::to_string(p->fixed.size()) + " fixed-joint flags for " +
                                    std::to_string(p->layout.joints.size()) + " joints");
  }
  return Status();
}

TrackModel ikbp_model_for(const stream::StreamHeader& h, const IkbpParams& p) {
  if (h.version < 2) return make_ikbp_model(h.skeleton, p.layout, h.position_rule, h.lambda);
  return make_ikbp_model_v2(h.skeleton, p, h.position_rule, h.lambda);
}

}  // namespace motion::codecs
