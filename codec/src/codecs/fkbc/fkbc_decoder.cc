// FKBC decoding: converted-angle tracks from the wavelet signals, then Euler channels.
#include "codecs/fkbc/fkbc_decoder.h"

#include <algorithm>
#include <memory>

#include "codecs/fkbc/fkbc_model.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

}  // namespace

StatusOr<ProgressiveCodec> fkbc_codec(const stream::StreamHeader& h) {
  MOTION_ASSIGN_OR_RETURN(FkbcParams p, read_fkbc_params(h));
  auto model = std::make_shared<TrackModel>(std::move(p.model));
  ProgressiveCodec codec;
  codec.setup = fkbc_setup(*model, track_steps(*model, h.step, p.exponents), p.roi);
  codec.setup.geometry = p.geometry;
  const Skeleton skeleton = h.skeleton;
  const PositionRule rule = h.position_rule;
  codec.to_rows = [model, skeleton, rule](const std::vector<std::vector<double>>& signals, int frames,
                                          double* rows) -> Status {
    ConvertedClip conv;
    conv.layout = model->layout;
    conv.frames = frames;
    conv.angles.assign(at(frames) * model->layout.joints.size() * 3, 0.0);
    conv.positions.assign(at(frames) * model->position_channels.size(), 0.0);
    for (std::size_t t = 0; t < model->tracks.size(); ++t) {
      const Track& k = model->tracks[t];
      for (int f = 0; f < frames; ++f) {
        const double v = signals[t][at(f)];
        if (k.kind == kTrackPosition) {
          conv.positions[at(f) * model->position_channels.size() + at(k.position)] = v;
        } else {
          conv.at(f, k.joint)[k.component] = v;
        }
      }
    }
    Clip clip;
    clip.skeleton = skeleton;
    clip.position_rule = rule;
    clip.frames = frames;
    clip.values.assign(at(frames) * at(skeleton.channel_count()), 0.0);
    MOTION_RETURN_IF_ERROR(from_converted(conv, &clip));
    std::copy(clip.values.begin(), clip.values.end(), rows);
    return Status();
  };
  return codec;
}

}  // namespace motion::codecs
