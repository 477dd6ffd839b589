// FKBC encoding: track signals with forward-kinematics compensation.
#include "codecs/fkbc/fkbc_encoder.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "motion/kinematics.h"
#include "progressive/progressive_encoder.h"
#include "tracks/decoded_place.h"
#include "tracks/fk_compensation.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

double unwrap(double x, double prev, double period) { return x + period * std::round((prev - x) / period); }

// The encoder's view of one segment: the targets and what is decoded so far.
class FkbcSource {
 public:
  FkbcSource(const TrackModel& m, const ConvertedClip& target, const std::vector<std::vector<Transform>>& world,
             bool fk)
      : m_(m), target_(target), world_(world), fk_(fk) {}

  void begin_segment(int first, int frames) {
    first_ = first;
    frames_ = frames;
    decoded_.layout = m_.layout;
    decoded_.frames = frames;
    decoded_.angles.assign(at(frames) * m_.layout.joints.size() * 3, 0.0);
    decoded_.positions.assign(at(frames) * m_.position_channels.size(), 0.0);
    rows_.clear();
    places_.assign(at(frames) * at(m_.skeleton.node_count()), Place());
  }

  std::vector<double> signal(int track) {
    const Track& t = m_.tracks[at(track)];
    std::vector<double> x(at(frames_));
    const std::size_t pc = m_.position_channels.size();
    // (theta, phi) are aimed once per segment, at the joint's first track.
    const bool aimed = t.kind != kTrackPosition && t.kind != kTrackEuler && t.kind != kTrackPsi;
    if (aimed && t.component == 0) aim_segment(t.joint);
    for (int f = 0; f < frames_; ++f) {
      const int g = first_ + f;
      switch (t.kind) {
        case kTrackPosition: x[at(f)] = target_.positions[at(g) * pc + at(t.position)]; break;
        case kTrackEuler: {
          const double v = target_.at(g, t.joint)[t.component];
          x[at(f)] = f == 0 ? v : unwrap(v, x[at(f - 1)], 360.0);
          break;
        }
        case kTrackPsi: x[at(f)] = twist(f, t.joint, f == 0 ? target_.at(g, t.joint)[2] : x[at(f - 1)]); break;
        default: x[at(f)] = aimed_[at(f)][t.component]; break;
      }
    }
    return x;
  }

  void decoded(int track, const std::vector<double>& v) {
    const Track& t = m_.tracks[at(track)];
    if (t.kind == kTrackPosition) rows_.clear();  // rebuilt once the angles need them
    for (int f = 0; f < frames_; ++f) {
      if (t.kind == kTrackPosition) {
        decoded_.positions[at(f) * m_.position_channels.size() + at(t.position)] = v[at(f)];
      } else {
        decoded_.at(f, t.joint)[t.component] = v[at(f)];
      }
    }
  }

 private:
  // (theta, phi) of joint j over the segment: aimed from the decoded joint at
  // the true child (FK compensation), or the true angles.
  void aim_segment(int j) {
    const JointAngleSpec& spec = m_.layout.joints[at(j)];
    aimed_.assign(at(frames_), {0.0, 0.0});
    for (int f = 0; f < frames_; ++f) {
      const double* truth = target_.at(first_ + f, j);
      const double prev_phi = f == 0 ? truth[1] : aimed_[at(f - 1)][1];
      double theta = truth[0];
      double phi = unwrap(truth[1], prev_phi, 2.0 * std::numbers::pi);
      if (fk_) {
        const Node& child = m_.skeleton.nodes[at(spec.primary_child)];
        aim_link(spec, place(f, spec.node).position, local_translation(child, row(f), m_.rule), world_[at(first_ + f)],
                 prev_phi, &theta, &phi);
      }
      aimed_[at(f)] = {theta, phi};
    }
  }

  // The closed-loop twist of joint j in frame f against the decoded parent and direction.
  double twist(int f, int j, double prev) {
    const JointAngleSpec& spec = m_.layout.joints[at(j)];
    const double* a = decoded_.at(f, j);
    const double psi = closed_loop_twist(spec, place(f, spec.node).parent_rotation, a[0], a[1],
                                         world_[at(first_ + f)][at(spec.node)].rotation);
    return unwrap(psi, prev, 2.0 * std::numbers::pi);
  }

  // A frame row of the decoded position channels (others 0).
  const double* row(int f) {
    if (rows_.empty()) {
      const std::size_t channels = at(m_.skeleton.channel_count());
      const std::size_t pc = m_.position_channels.size();
      rows_.assign(at(frames_) * channels, 0.0);
      for (int g = 0; g < frames_; ++g) {
        for (std::size_t p = 0; p < pc; ++p)
          rows_[at(g) * channels + at(m_.position_channels[p])] = decoded_.positions[at(g) * pc + p];
      }
    }
    return rows_.data() + at(f) * at(m_.skeleton.channel_count());
  }

  // Where `node` is in frame f by its ancestors' decoded values, which are
  // final once asked for (tracks are coded parents first), so it is kept.
  const DecodedPlace& place(int f, int node) {
    Place& p = places_[at(f) * at(m_.skeleton.node_count()) + at(node)];
    if (p.ready) return p.place;
    const Node& n = m_.skeleton.nodes[at(node)];
    const Eigen::Vector3d t = local_translation(n, row(f), m_.rule);
    if (n.parent < 0) {
      p.place.position = t;
      p.place.parent_rotation.setIdentity();
    } else {
      const DecodedPlace& up = place(f, n.parent);
      const Eigen::Matrix3d w = parent_world(f, n.parent, up);
      p.place.position = up.position + w * t;
      p.place.parent_rotation = w;
    }
    p.ready = true;
    return p.place;
  }

  // The world rotation of `node` from its place (its parent's rotation) and decoded angles.
  Eigen::Matrix3d parent_world(int f, int node, const DecodedPlace& at_node) const {
    const int j = m_.joint_of_node[at(node)];
    if (j < 0) return at_node.parent_rotation;
    return rebuild_joint_rotation(m_.skeleton.nodes[at(node)], m_.layout.joints[at(j)], at_node.parent_rotation,
                                  decoded_.at(f, j));
  }

  struct Place {
    DecodedPlace place;
    bool ready = false;
  };

  const TrackModel& m_;
  const ConvertedClip& target_;
  const std::vector<std::vector<Transform>>& world_;
  bool fk_;
  int first_ = 0;
  int frames_ = 0;
  ConvertedClip decoded_;
  std::vector<std::array<double, 2>> aimed_;
  std::vector<double> rows_;
  std::vector<Place> places_;  // frames x nodes
};

}  // namespace

StepPlan fkbc_step_plan(const Clip& clip, double shell) {
  const TrackModel m = make_fkbc_model(clip.skeleton, choose_angle_layout(clip), clip.position_rule);
  const std::vector<double> links = clip_link_lengths(clip);
  return StepPlan{default_track_exponents(m, shell, &links), track_owners(m)};
}

StatusOr<EncodedStream> encode_fkbc(const Clip& clip, stream::StreamHeader header, const RoiSpec& roi,
                                    bool fk_compensation, const std::vector<int>* given, bool favour_speed) {
  MOTION_RETURN_IF_ERROR(check_rotation_channels(clip.skeleton, "FKBC"));
  const AngleLayout layout = choose_angle_layout(clip);
  const TrackModel model = make_fkbc_model(clip.skeleton, layout, clip.position_rule);
  const std::vector<double> links = clip_link_lengths(clip);
  const std::vector<int> exponents = given ? *given : default_track_exponents(model, header.shell, &links);
  const ProgressiveSetup setup = fkbc_setup(model, track_steps(model, header.step, exponents), roi);
  MOTION_ASSIGN_OR_RETURN(ConvertedClip target, to_converted(clip, layout));
  std::vector<std::vector<Transform>> world(at(clip.frames));
  for (int f = 0; f < clip.frames; ++f)
    world_transforms(clip.skeleton, clip.frame(f), clip.position_rule, &world[at(f)]);
  header.params =
      write_fkbc_params(Geometry{0, header.frames, header.segment_frames}, model, exponents, roi, fk_compensation);
  FkbcSource fkbc(model, target, world, fk_compensation);
  ProgressiveSource source{[&](int first, int frames) { fkbc.begin_segment(first, frames); },
                           [&](int t) { return fkbc.signal(t); },
                           [&](int t, const std::vector<double>& v) { fkbc.decoded(t, v); }};
  EncodedStream out;
  MOTION_RETURN_IF_ERROR(encode_progressive(clip.frames, setup, header, source, out, favour_speed));
  out.header = std::move(header);
  return out;
}

}  // namespace motion::codecs
