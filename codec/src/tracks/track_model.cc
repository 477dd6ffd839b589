#include "tracks/track_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "motion/kinematics.h"
#include "quant/step_hierarchy.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

}  // namespace

TrackModel make_track_base(const Skeleton& sk, const AngleLayout& layout, PositionRule rule) {
  TrackModel m;
  m.skeleton = sk;
  m.layout = layout;
  m.rule = rule;
  m.joint_of_node.assign(at(sk.node_count()), -1);
  for (std::size_t k = 0; k < layout.joints.size(); ++k)
    m.joint_of_node[at(layout.joints[k].node)] = static_cast<int>(k);
  for (const Node& n : sk.nodes) {
    for (std::size_t i = 0; i < n.channels.size(); ++i) {
      if (is_position(n.channels[i])) m.position_channels.push_back(n.first_channel + static_cast<int>(i));
    }
  }
  m.derived.assign(layout.joints.size(), false);
  m.var_of_joint.assign(layout.joints.size(), -1);
  for (std::size_t p = 0; p < m.position_channels.size(); ++p)
    m.tracks.push_back({kTrackPosition, -1, 0, static_cast<int>(p), -1});
  for (int n = 0; n < sk.node_count(); ++n) m.chains.push_back(sk.chain_to(n));
  return m;
}

void finish_tracks(TrackModel* m) {
  m->position_tracks = static_cast<int>(m->position_channels.size());
  m->last_track.assign(m->layout.joints.size(), -1);
  for (std::size_t i = 0; i < m->tracks.size(); ++i) {
    if (m->tracks[i].joint >= 0) m->last_track[at(m->tracks[i].joint)] = static_cast<int>(i);
  }
}

std::vector<double> clip_link_lengths(const Clip& clip) {
  const Skeleton& sk = clip.skeleton;
  std::vector<double> links(at(sk.node_count()), 0.0);
  std::vector<Transform> world;
  for (int f = 0; f < clip.frames; ++f) {
    world_transforms(sk, clip.frame(f), clip.position_rule, &world);
    for (int n = 0; n < sk.node_count(); ++n) {
      const int p = sk.nodes[at(n)].parent;
      if (p >= 0) links[at(n)] = std::max(links[at(n)], (world[at(n)].translation - world[at(p)].translation).norm());
    }
  }
  return links;
}

std::vector<int> default_track_exponents(const TrackModel& m, double shell, const std::vector<double>* links) {
  const Skeleton& sk = m.skeleton;
  const std::vector<double> reach = node_reaches(sk);
  const double ref = reference_arm(sk, reach);
  // The arm of a link ending at node c.
  auto link = [&](int c) {
    const double rigid = sk.nodes[at(c)].offset.norm();
    const double animated = links ? (*links)[at(c)] : 0.0;
    return animated > 1.05 * rigid ? animated : rigid;  // within 5 %: the OFFSET, as without `links`
  };
  std::vector<int> e;
  for (const Track& t : m.tracks) {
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
          // A link that moves well beyond its OFFSET (animated) may point anywhere: all of it is lever.
          const double perpendicular = link(c) > 1.05 * o.norm() ? link(c) : (o - o.dot(s->u0) * s->u0).norm();
          arm = std::max(arm, perpendicular + 0.25 * reach[at(c)]);
        }
        e.push_back(step_exponent(ref, arm));
        break;
      }
      default: e.push_back(step_exponent(ref, link(s->primary_child))); break;
    }
  }
  return e;
}

Status check_rotation_channels(const Skeleton& sk, const char* codec) {
  for (const Node& n : sk.nodes) {
    const auto rotations =
        std::count_if(n.channels.begin(), n.channels.end(), [](Channel c) { return is_rotation(c); });
    if (rotations > 3) {
      return Status(ErrorCode::kUnsupported, "joint '" + n.name + "' has " + std::to_string(rotations) +
                                                 " rotation channels; " + codec +
                                                 " codes at most 3 (the spblf codec codes any number)");
    }
  }
  return Status();
}

std::vector<int> track_owners(const TrackModel& m) {
  std::vector<int> owners;
  for (const Track& t : m.tracks) {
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

std::vector<double> track_steps(const TrackModel& m, double base, const std::vector<int>& exponents) {
  const double ref = reference_arm(m.skeleton, node_reaches(m.skeleton));
  const double radians = std::numbers::pi / 180.0;
  std::vector<double> steps(m.tracks.size());
  for (std::size_t i = 0; i < m.tracks.size(); ++i) {
    const int k = m.tracks[i].kind;
    double unit = base;  // file units, degrees
    if (k == kTrackPsi || k == kTrackChain || k == kTrackFree) unit = base * radians;
    if (k == kTrackTip) unit = base * radians * ref;  // the position error of a base-step rotation at the reference arm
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
  if (!r.ok() || joints != static_cast<std::uint64_t>(sk.joint_count()))
    return bad("joint count does not match the skeleton");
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
      const bool is_child =
          in_range && std::find(n.children.begin(), n.children.end(), s.primary_child) != n.children.end();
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

}  // namespace motion::codecs
