// IKBP encoding: targets from the clip, residuals chosen in the closed loop.
#include "codecs/ikbp/ikbp_encoder.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "codecs/ikbp/ikbp_loop.h"
#include "codecs/ikbp/ikbp_model.h"
#include "codecs/ikbp/ikbp_model_v2.h"
#include "entropy/range_encoder.h"
#include "entropy/residual_encoder.h"
#include "motion/kinematics.h"
#include "quant/step_too_fine.h"
#include "stream/byte_writer.h"
#include "stream/chunk_framing.h"
#include "stream/crc32c.h"
#include "tracks/fk_compensation.h"

namespace motion::codecs {
namespace {

class EncoderIO : public ResidualIO {
 public:
  EncoderIO(const TrackModel& m, const ConvertedClip& target, const std::vector<std::vector<Eigen::Vector3d>>& tips,
            const std::vector<std::vector<Transform>>& world, int first, const ConvertedClip* decoded, SymbolLog* log)
      : m_(m), target_(target), tips_(tips), world_(world), first_(first), decoded_(decoded), log_(log),
        aimed_(m.layout.joints.size(), Eigen::Vector2d::Zero()), has_aim_(m.layout.joints.size(), false),
        coded_frame_(m.layout.joints.size(), -1) {}

  // FK compensation: the link of joint j aims from its decoded position at its
  // primary child's true one, so errors do not add up down the chain.
  void begin_joint(int frame, int joint, const ConvertedClip& decoded) override {
    const JointAngleSpec& spec = m_.layout.joints[static_cast<std::size_t>(joint)];
    has_aim_[static_cast<std::size_t>(joint)] = false;
    // Only once every ancestor's direction of this frame is decoded (derived
    // links and joints coded later are not): the aim must use what the decoder has.
    for (int a = m_.skeleton.nodes[static_cast<std::size_t>(spec.node)].parent; a >= 0;
         a = m_.skeleton.nodes[static_cast<std::size_t>(a)].parent) {
      const int ja = m_.joint_of_node[static_cast<std::size_t>(a)];
      if (ja >= 0 && m_.layout.joints[static_cast<std::size_t>(ja)].kind == AngleKind::kSwingTwist &&
          coded_frame_[static_cast<std::size_t>(ja)] != frame) {
        return;
      }
    }
    double theta = 0.0;
    double phi = 0.0;
    if (!aim_link(spec, decoded_place(m_, decoded, frame, spec.node, places).position,
                  decoded_translation(m_, decoded, frame, spec.primary_child),
                  world_[static_cast<std::size_t>(first_ + frame)], target_.at(first_ + frame, joint)[1], &theta,
                  &phi)) {
      return;
    }
    has_aim_[static_cast<std::size_t>(joint)] = true;
    aimed_[static_cast<std::size_t>(joint)] = Eigen::Vector2d(theta, phi);
  }

  std::int64_t residual(int frame, int track, double predicted, double step, entropy::ResidualModel& model) override {
    const Track& t = m_.tracks[static_cast<std::size_t>(track)];
    const int f = first_ + frame;
    double actual = 0.0;
    switch (t.kind) {
      case kTrackPosition:
        actual = target_.positions[static_cast<std::size_t>(f) * m_.position_channels.size() +
                                   static_cast<std::size_t>(t.position)];
        break;
      case kTrackTip: actual = tips_[static_cast<std::size_t>(f)][static_cast<std::size_t>(t.tip)][t.component]; break;
      case kTrackPsi: {
        // Closed loop: the twist against the decoded parent and direction.
        const JointAngleSpec& spec = m_.layout.joints[static_cast<std::size_t>(t.joint)];
        const DecodedPlace place = decoded_place(m_, *decoded_, frame, spec.node, places);
        const double* a = decoded_->at(frame, t.joint);
        actual = closed_loop_twist(spec, place.parent_rotation, a[0], a[1],
                                   world_[static_cast<std::size_t>(f)][static_cast<std::size_t>(spec.node)].rotation);
        break;
      }
      case kTrackChain:
      case kTrackFree:
        actual = has_aim_[static_cast<std::size_t>(t.joint)] ? aimed_[static_cast<std::size_t>(t.joint)][t.component]
                                                             : target_.at(f, t.joint)[t.component];
        break;
      default: actual = target_.at(f, t.joint)[t.component]; break;
    }
    // Angles are periodic: code the representative nearest the prediction.
    const bool periodic = t.kind == kTrackEuler || t.kind == kTrackPsi ||
                          (t.component == 1 && t.kind != kTrackTip && t.kind != kTrackPosition);
    if (periodic) {
      const double period = t.kind == kTrackEuler ? 360.0 : 2.0 * std::numbers::pi;
      actual += period * std::round((predicted - actual) / period);
    }
    const double x = (actual - predicted) / step;
    std::int64_t r = 0;
    if (std::fabs(x) < 4.0e15) {
      r = std::llround(x);
    } else {
      overflow_ = true;
    }
    entropy::encode_residual(t.kind == kTrackTip ? tip_rc_ : rc_, model, r);
    if ((t.kind == kTrackChain || t.kind == kTrackFree) && t.component == 1)
      coded_frame_[static_cast<std::size_t>(t.joint)] = frame;
    if (log_) log_->by_class[t.kind].push_back(r);
    return r;
  }

  bool overflow() const { return overflow_; }
  // varint size of the tip stream, the tip stream, the CRC-32C of those two
  // (so that a trajectory read checks the tips without the rest), the main stream.
  std::vector<std::uint8_t> finish() {
    const std::vector<std::uint8_t> tips = tip_rc_.finish();
    const std::vector<std::uint8_t> main = rc_.finish();
    stream::ByteWriter w;
    w.varint(tips.size());
    w.bytes(tips);
    w.u32(stream::crc32c(w.data().data(), w.size()));
    w.bytes(main);
    return w.take();
  }

 private:
  const TrackModel& m_;
  const ConvertedClip& target_;
  const std::vector<std::vector<Eigen::Vector3d>>& tips_;
  const std::vector<std::vector<Transform>>& world_;
  int first_;
  const ConvertedClip* decoded_;  // the segment the loop is decoding
  SymbolLog* log_;
  std::vector<Eigen::Vector2d> aimed_;
  std::vector<bool> has_aim_;
  std::vector<int> coded_frame_;  // per joint: the last frame whose (theta, phi) were coded
  entropy::RangeEncoder rc_;
  entropy::RangeEncoder tip_rc_;
  bool overflow_ = false;
};

}  // namespace

namespace {

// The model `clip` is coded with, by the header's version, with its
// parameters (exponents: revision 2's defaults; the caller may replace them).
TrackModel encoder_model(const Clip& clip, const stream::StreamHeader& h, const IkbpSettings& settings,
                         const ConvertedClip& target, IkbpParams* p) {
  p->layout = target.layout;
  p->settings = settings;
  if (h.version < 2) {
    TrackModel m = make_ikbp_model(clip.skeleton, p->layout, clip.position_rule, h.lambda);
    p->exponents = default_track_exponents(m, h.shell);
    return m;
  }
  p->settings.revision = 2;
  find_fixed_joints(target, p);
  TrackModel m = make_ikbp_model_v2(clip.skeleton, *p, clip.position_rule, h.lambda);
  p->exponents = ikbp_v2_exponents(m, clip, h.shell);
  return m;
}

}  // namespace

StepPlan ikbp_step_plan(const Clip& clip, const stream::StreamHeader& header) {
  const AngleLayout layout = choose_angle_layout(clip);
  if (header.version < 2) {
    const TrackModel model = make_ikbp_model(clip.skeleton, layout, clip.position_rule, header.lambda);
    return StepPlan{default_track_exponents(model, header.shell), track_owners(model)};
  }
  StatusOr<ConvertedClip> target = to_converted(clip, layout);
  if (!target.ok()) return StepPlan{};  // encode_ikbp reports it
  IkbpParams p;
  const TrackModel model = encoder_model(clip, header, IkbpSettings{}, *target, &p);
  return StepPlan{p.exponents, track_owners(model)};
}

StatusOr<EncodedStream> encode_ikbp(const Clip& clip, stream::StreamHeader header, const IkbpSettings& settings,
                                    const std::vector<int>* given) {
  MOTION_RETURN_IF_ERROR(check_rotation_channels(clip.skeleton, "IKBP"));
  const AngleLayout layout = choose_angle_layout(clip);
  MOTION_ASSIGN_OR_RETURN(ConvertedClip target, to_converted(clip, layout));
  IkbpParams params;
  const TrackModel model = encoder_model(clip, header, settings, target, &params);
  if (Status s = check_ikbp_tips(model); !s.ok()) {
    return Status(s.code(), s.message() + "; encode it with the codec spblf, fkbc, ibkf or dwt");
  }
  if (given) params.exponents = *given;
  const std::vector<int>& exponents = params.exponents;
  const std::vector<double> steps = track_steps(model, header.step, exponents);
  std::vector<std::vector<Eigen::Vector3d>> tips(static_cast<std::size_t>(clip.frames));
  std::vector<std::vector<Transform>> world(static_cast<std::size_t>(clip.frames));
  for (int f = 0; f < clip.frames; ++f) {
    world_transforms(clip.skeleton, clip.frame(f), clip.position_rule, &world[static_cast<std::size_t>(f)]);
    for (int t : model.tips)
      tips[static_cast<std::size_t>(f)].push_back(
          world[static_cast<std::size_t>(f)][static_cast<std::size_t>(t)].translation);
  }
  header.params = header.version < 2 ? write_ikbp_params(model, exponents) : write_ikbp_params_v2(params);
  EncodedStream out;
  const Status coded =
      encode_segments(clip.frames, header, out, [&](int first, int frames) -> StatusOr<std::vector<std::uint8_t>> {
        ConvertedClip decoded;
        EncoderIO io(model, target, tips, world, first, &decoded, &out.log);
        MOTION_RETURN_IF_ERROR(run_ikbp_segment(model, steps, frames, io, &decoded));
        if (io.overflow()) return step_too_fine("an IKBP residual", "4e15", header.step);
        return with_checksum(converted_checksum(decoded), io.finish());
      });
  MOTION_RETURN_IF_ERROR(coded);
  out.header = std::move(header);
  return out;
}

}  // namespace motion::codecs
