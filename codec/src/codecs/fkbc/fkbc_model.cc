// FKBC: the track model and the parameter block.
#include "codecs/fkbc/fkbc_model.h"

#include <algorithm>

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

constexpr std::uint8_t kFlagFkCompensation = 1;

int track_class(int kind) {
  switch (kind) {
    case kTrackPosition: return 0;
    case kTrackEuler: return 1;
    case kTrackPsi: return 3;
    default: return 2;
  }
}

}  // namespace

TrackModel make_fkbc_model(const Skeleton& sk, const AngleLayout& layout, PositionRule rule) {
  TrackModel m = make_track_base(sk, layout, rule);
  for (std::size_t j = 0; j < layout.joints.size(); ++j) {
    const JointAngleSpec& s = layout.joints[j];
    if (s.kind == AngleKind::kEuler) {
      for (int c = 0; c < s.rotation_channels && c < 3; ++c)
        m.tracks.push_back({kTrackEuler, static_cast<int>(j), c, -1, -1});
      continue;
    }
    for (int c = 0; c < 3; ++c) m.tracks.push_back({c < 2 ? kTrackFree : kTrackPsi, static_cast<int>(j), c, -1, -1});
  }
  finish_tracks(&m);
  return m;
}

namespace {

// ROI tracks: every track on the path from a root to each ROI node (the
// joints' rotations and the nodes' position channels), since with FK
// compensation a node's error is its link's plus the radial part of its
// parent's, and so on up the chain.
std::vector<bool> roi_tracks(const TrackModel& m, const std::vector<int>& nodes) {
  std::vector<bool> joint_in(m.layout.joints.size(), false);
  std::vector<bool> channel_in(at(m.skeleton.channel_count()), false);
  for (int n : nodes) {
    for (int k : m.skeleton.chain_to(n)) {
      const Node& node = m.skeleton.nodes[at(k)];
      if (m.joint_of_node[at(k)] >= 0 && k != n) joint_in[at(m.joint_of_node[at(k)])] = true;
      for (std::size_t c = 0; c < node.channels.size(); ++c) channel_in[at(node.first_channel) + c] = true;
    }
  }
  std::vector<bool> out;
  for (const Track& t : m.tracks) {
    out.push_back(t.kind == kTrackPosition ? channel_in[at(m.position_channels[at(t.position)])]
                                           : joint_in[at(t.joint)]);
  }
  return out;
}

}  // namespace

std::vector<std::uint8_t> write_fkbc_params(const Geometry& g, const TrackModel& m, const std::vector<int>& exponents,
                                            const RoiSpec& roi, bool fk_compensation) {
  stream::ByteWriter w;
  write_geometry(w, g);
  write_angle_layout(w, m.layout);
  write_exponents(w, exponents);
  w.u8(fk_compensation ? kFlagFkCompensation : 0);
  w.u8(static_cast<std::uint8_t>(roi.shift));
  w.varint(roi.nodes.size());
  for (int n : roi.nodes) w.varint(static_cast<std::uint64_t>(n));
  w.varint(roi.frames.size());
  for (const auto& [a, b] : roi.frames) {
    w.varint(static_cast<std::uint64_t>(a));
    w.varint(static_cast<std::uint64_t>(b));
  }
  return w.take();
}

ProgressiveSetup fkbc_setup(const TrackModel& m, const std::vector<double>& steps, const RoiSpec& roi) {
  ProgressiveSetup setup;
  const std::vector<bool> in_roi = roi_tracks(m, roi.nodes);
  for (std::size_t t = 0; t < m.tracks.size(); ++t) {
    setup.tracks.push_back(WaveletTrack{track_class(m.tracks[t].kind), steps[t], in_roi[t]});
  }
  setup.roi_frames = roi.frames;
  setup.shift = roi.shift;
  return setup;
}

StatusOr<FkbcParams> read_fkbc_params(const stream::StreamHeader& h) {
  const auto bad = [&h](const std::string& what) { return stream::params_error(h, "FKBC", what); };
  stream::ByteReader r = stream::params_reader(h);
  FkbcParams p;
  Geometry& geometry = p.geometry;
  MOTION_RETURN_IF_ERROR(read_geometry(h, r, &geometry));
  AngleLayout layout;
  std::vector<int>& exponents = p.exponents;
  Status st = read_angle_layout(h.skeleton, r, &layout);
  if (st.ok()) st = read_exponents(r, &exponents);
  if (!st.ok()) return bad(st.message());
  p.model = make_fkbc_model(h.skeleton, layout, h.position_rule);
  const TrackModel* model = &p.model;
  if (exponents.size() != model->tracks.size()) {
    return bad(std::to_string(exponents.size()) + " step exponents for " + std::to_string(model->tracks.size()) +
               " tracks");
  }
  if (!(h.step > 0)) return bad("the base step must be positive");
  RoiSpec& roi = p.roi;
  (void)r.u8();  // flags
  roi.shift = r.u8();
  const std::uint64_t nodes = r.count(r.remaining(), "ROI node count");
  for (std::uint64_t i = 0; i < nodes && r.ok(); ++i)
    roi.nodes.push_back(static_cast<int>(r.count(static_cast<std::uint64_t>(h.skeleton.node_count() - 1), "ROI node")));
  const std::uint64_t ranges = r.count(r.remaining(), "ROI frame range count");
  for (std::uint64_t i = 0; i < ranges && r.ok(); ++i) {
    const int a = static_cast<int>(r.count(geometry.frames - 1, "ROI first frame"));
    const int b = static_cast<int>(r.count(geometry.frames - 1, "ROI last frame"));
    if (r.ok() && b < a) return bad("ROI frame range " + std::to_string(a) + ".." + std::to_string(b) + " is empty");
    roi.frames.emplace_back(a, b);
  }
  if (!r.ok()) return bad(r.status().message());
  if (r.remaining() != 0) return bad("unexpected bytes at the end");
  if (roi.shift > 16) return bad("ROI shift " + std::to_string(roi.shift) + " beyond 16");
  return p;
}

}  // namespace motion::codecs
