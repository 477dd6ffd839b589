// The public codec API (motion/codec.h): option checks, the max-error loop,
// and range decoding over the chunk index.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#include "api/codec_table.h"
#include "api/layer_errors.h"
#include "codecs/ikbp/ikbp_model.h"
#include "core/work_budget.h"
#include "entropy/symbol_entropy.h"
#include "motion/codec.h"
#include "motion/encode_option_table.h"
#include "motion/kinematics.h"
#include "motion/metrics.h"
#include "stream/stream_header.h"

namespace motion {
namespace {

// Bounds of the default segment length (frames), whatever the frame time says.
constexpr double kMinDefaultSegment = 16;
constexpr double kMaxDefaultSegment = 8192;
constexpr int kMaxErrorRounds = 16;

struct Trial {
  std::vector<std::uint8_t> bytes;
  codecs::SymbolLog log;
};

using Extras = codecs::EncodeExtras;

StatusOr<Trial> encode_once(const Clip& clip, const stream::StreamHeader& header, const Extras& extras,
                            const std::vector<int>* exponents = nullptr) {
  const codecs::CodecEntry* codec = codecs::find_codec(header.codec);
  if (!codec)
    return Status(ErrorCode::kUnsupported, "unknown codec id " + std::to_string(static_cast<int>(header.codec)));
  MOTION_ASSIGN_OR_RETURN(codecs::EncodedStream enc, codecs::encode_with(*codec, clip, header, extras, exponents));
  Trial t;
  t.bytes = stream::write_stream(enc.header, enc.chunks);
  t.log = std::move(enc.log);
  return t;
}

// Option errors name options as EncodeOptions fields and JSON keys do ("levels"),
// motion/encode_option_table.h; callers with other names check first.
Status check_options(const Clip& clip, const EncodeOptions& o) {
  if (clip.frames < 1) return Status(ErrorCode::kInvalidArgument, "the clip has no frames");
  if (std::optional<OptionError> e = check_encode_options(o, &clip)) {
    return Status(ErrorCode::kInvalidArgument, e->render(OptionSyntax::kJson));
  }
  return Status();
}

StatusOr<Extras> resolve_extras(const Clip& clip, const EncodeOptions& o) {
  Extras e;
  e.fk_compensation = o.fk_compensation;
  e.ikbp.revision = o.ikbp_revision == 2 ? 2 : 1;
  if (o.ik_velocity >= 0) e.ikbp.velocity_weight = o.ik_velocity;
  if (o.ik_tip_velocity >= 0) e.ikbp.tip_velocity_weight = o.ik_tip_velocity;
  e.favour_speed = o.favour_speed;
  for (const std::string& name : o.roi_joints) {
    const int node = clip.skeleton.find(name);
    if (node < 0) return Status(ErrorCode::kInvalidArgument, "\"roi_joints\": no joint named '" + name + "'");
    e.roi.nodes.push_back(node);
  }
  e.roi.frames = o.roi_frames;
  if (!e.roi.nodes.empty() || !e.roi.frames.empty()) e.roi.shift = kRoiShift;
  return e;
}

double entropy_bits(const codecs::SymbolLog& log) {
  double bits = 0;
  for (const auto& symbols : log.by_class) bits += entropy::zeroth_order_entropy_bits(symbols);
  return bits;
}

// Streams whose tips' trajectories are read from their own coded values (lossy
// IKBP): those values must hold the bound too, not only the forward kinematics
// of the whole decode (a tip error along its last link moves no joint). Folds
// each tip's error into `err` at the tip's node, from the values
// decode_trajectory returns (decode_ikbp_tips, each chunk's tips decoded once).
Status fold_tip_errors(const Clip& clip, const std::vector<std::uint8_t>& bytes, ErrorReport* err) {
  MOTION_ASSIGN_OR_RETURN(const stream::StreamHeader h, stream::parse_stream_header(bytes.data(), bytes.size()));
  const codecs::TipOps* ops = codecs::stream_tips(h);
  if (!ops) return Status();
  MOTION_ASSIGN_OR_RETURN(const std::vector<int> tips, ops->nodes(h));
  std::vector<Transform> world;
  for (std::size_t i = 0; i < h.chunks.size(); ++i) {
    const stream::ChunkEntry& c = h.chunks[i];
    MOTION_ASSIGN_OR_RETURN(const std::vector<std::vector<Eigen::Vector3d>> coded,
                            ops->decode(h, i, bytes.data() + c.offset, c.size, static_cast<int>(c.frames)));
    for (std::size_t k = 0; k < coded.size(); ++k) {
      world_transforms(clip.skeleton, clip.frame(static_cast<int>(c.first_frame + k)), clip.position_rule, &world);
      for (std::size_t t = 0; t < tips.size(); ++t) {
        const double e = (coded[k][t] - world[static_cast<std::size_t>(tips[t])].translation).norm();
        NodeError& ne = err->per_node[static_cast<std::size_t>(tips[t])];
        ne.max_position_error = std::max(ne.max_position_error, e);
        err->max_position_error = std::max(err->max_position_error, e);
      }
    }
  }
  return Status();
}

// The max-error search. Each round encodes, decodes what it wrote and measures
// every joint, End Site and virtual point; a stream is kept only when its
// measured maximum is within the bound (the smallest such stream wins). Between
// rounds the base step is scaled by the margin, and the values whose subtree
// shows less than half the worst error get a coarser step (those near it a finer one), so that the error
// budget is spread over the skeleton instead of set by its worst joint.
StatusOr<std::optional<Trial>> search_max_error(const Clip& clip, stream::StreamHeader header, const Extras& extras,
                                                double scale, int* attempts) {
  const double bound = header.max_error;
  codecs::StepPlan plan = codecs::find_codec(header.codec)->step_plan(clip, header);
  const Skeleton& sk = clip.skeleton;
  std::optional<Trial> best;
  double step = bound / (0.02 * scale);
  int since_best = 0;
  for (*attempts = 1; *attempts <= kMaxErrorRounds; ++*attempts) {
    header.step = step;
    StatusOr<Trial> round = encode_once(clip, header, extras, &plan.exponents);
    // The codec cannot go this fine (a bound far below what the clip's values
    // allow, a huge shell): what the search has, else the lossless stream.
    if (round.status().code() == ErrorCode::kStepTooFine) break;
    MOTION_ASSIGN_OR_RETURN(Trial t, std::move(round));
    MOTION_ASSIGN_OR_RETURN(Clip back, decode_stream(t.bytes.data(), t.bytes.size()));
    MOTION_ASSIGN_OR_RETURN(ErrorReport err, compare_clips(clip, back, header.shell));
    if (has_chunk_heads(header.codec, header.mode)) MOTION_RETURN_IF_ERROR(fold_tip_errors(clip, t.bytes, &err));
    const double worst = std::max(err.max_position_error, err.max_shell_error);
    if (worst <= bound && (!best || t.bytes.size() < best->bytes.size())) {
      best = std::move(t);
      since_best = 0;
    } else if (best && ++since_best >= 4) {
      break;  // four rounds without a smaller stream that holds the bound
    }
    SearchProgress progress;
    progress.round = *attempts;
    progress.rounds_left = std::min(kMaxErrorRounds - *attempts, best ? 4 - since_best : kMaxErrorRounds);
    progress.worst = worst;
    progress.bound = bound;
    core::report_search_round(progress);
    if (!(worst > 0)) {
      step *= 2.0;
      continue;
    }
    step *= std::clamp(0.97 * bound / worst, 0.25, 2.0);
    // Worst error in each node's subtree (its own position and virtual points included).
    std::vector<double> sub(static_cast<std::size_t>(sk.node_count()), 0.0);
    for (int i = sk.node_count() - 1; i >= 0; --i) {
      const NodeError& ne = err.per_node[static_cast<std::size_t>(i)];
      double& si = sub[static_cast<std::size_t>(i)];
      si = std::max(si, std::max(ne.max_position_error, ne.max_shell_error));
      const int parent = sk.nodes[static_cast<std::size_t>(i)].parent;
      if (parent >= 0) sub[static_cast<std::size_t>(parent)] = std::max(sub[static_cast<std::size_t>(parent)], si);
    }
    for (std::size_t k = 0; k < plan.exponents.size(); ++k) {
      const double rel = sub[static_cast<std::size_t>(plan.owners[k])] / worst;
      if (rel < 0.5 && plan.exponents[k] < 60) plan.exponents[k] += rel < 0.25 ? 2 : 1;
      if (rel > 0.9 && plan.exponents[k] > -60) plan.exponents[k] -= 1;
    }
    if (step < 1e-12) break;
  }
  return best;
}

// The header's layer steps for the options (check_options has checked them):
// none for one layer.
std::vector<std::uint32_t> layer_steps(const EncodeOptions& o) {
  const int layers = layer_count(o);
  if (layers == 1) return {};
  if (!o.layer_steps.empty()) return std::vector<std::uint32_t>(o.layer_steps.begin(), o.layer_steps.end());
  return std::vector<std::uint32_t>(std::end(kDefaultLayerSteps) - layers, std::end(kDefaultLayerSteps));
}

}  // namespace

int default_segment_frames(double frame_time, bool wavelet, int levels) {
  const double seconds =
      kDefaultSegmentSeconds / (frame_time > 0 && std::isfinite(frame_time) ? frame_time : 1.0 / 30.0);
  const double frames = std::clamp(std::round(seconds), kMinDefaultSegment, kMaxDefaultSegment);
  if (!wavelet) return static_cast<int>(frames);
  int n = 1 << std::clamp(levels, 0, 8);
  while (n < frames) n *= 2;
  return n;
}

StatusOr<std::vector<std::uint8_t>> encode_clip(const Clip& clip, const EncodeOptions& options, EncodeReport* report) {
  MOTION_RETURN_IF_ERROR(check_options(clip, options));
  const double height = skeleton_height(clip);
  const double scale = std::isfinite(height) && height > 0 ? height : 1.0;
  stream::StreamHeader header;
  header.codec = options.codec;
  header.mode = options.mode;
  header.position_rule = clip.position_rule;
  header.frames = static_cast<std::uint32_t>(clip.frames);
  header.frame_time = clip.frame_time;
  const codecs::CodecEntry& codec = *codecs::find_codec(options.codec);  // check_options: known
  const bool wavelet = codec.wavelet && options.mode != CodingMode::kLossless;
  if (wavelet) header.levels = static_cast<std::uint8_t>(options.levels >= 0 ? options.levels : kDefaultWaveletLevels);
  if (wavelet) header.layer_steps = layer_steps(options);
  header.segment_frames = static_cast<std::uint32_t>(
      options.segment > 0 ? options.segment : default_segment_frames(clip.frame_time, wavelet, header.levels));
  // check_options has refused a given segment that is not a multiple of 2^levels; the default is one.
  MOTION_ASSIGN_OR_RETURN(const Extras extras, resolve_extras(clip, options));
  header.skeleton = clip.skeleton;
  header.shell = options.mode == CodingMode::kMaxError
                     ? (options.shell >= 0 ? options.shell : kDefaultShellFraction * scale)
                     : 0.0;
  if (codec.lambda) {
    // Revision 2 is a version-2 stream; lossless IKBP streams have no model and stay version 1.
    const bool revision2 = extras.ikbp.revision == 2 && options.mode != CodingMode::kLossless;
    if (revision2) header.version = 2;
    const double fraction = revision2 ? codecs::kDefaultLambdaFractionV2 : codecs::kDefaultLambdaFraction;
    header.lambda = options.lambda >= 0 ? options.lambda : fraction * scale;
  }

  StatusOr<Trial> trial = Status(ErrorCode::kUnsupported, "");
  int attempts = 1;
  if (options.mode == CodingMode::kLossless) {
    trial = encode_once(clip, header, extras);
  } else if (options.mode == CodingMode::kStep) {
    header.step = options.step;
    trial = encode_once(clip, header, extras);
  } else {
    header.max_error = options.max_error > 0 ? options.max_error : kDefaultMaxErrorFraction * scale;
    MOTION_ASSIGN_OR_RETURN(std::optional<Trial> best, search_max_error(clip, header, extras, scale, &attempts));
    // Lossless meets every bound: it is the stream when no quantised one held,
    // or when it is the smaller (smooth synthetic clips printed to few digits).
    stream::StreamHeader exact = header;
    exact.mode = CodingMode::kLossless;
    exact.version = 1;
    exact.step = 0;
    exact.levels = 0;
    exact.layer_steps.clear();
    exact.segment_frames = static_cast<std::uint32_t>(
        options.segment > 0 ? options.segment : default_segment_frames(clip.frame_time, false, 0));
    Extras fallback = extras;
    fallback.lossless_fallback = true;
    trial = encode_once(clip, exact, fallback);
    if (trial.ok() && best && best->bytes.size() < trial->bytes.size()) trial = std::move(*best);
  }
  if (!trial.ok()) return trial.status();
  const double shell = header.shell > 0 ? header.shell : kDefaultShellFraction * scale;
  MOTION_RETURN_IF_ERROR(measure_layer_errors(clip, shell, &trial->bytes));
  if (report) {
    *report = EncodeReport();
    report->bytes = trial->bytes.size();
    report->values = static_cast<std::size_t>(clip.frames) * static_cast<std::size_t>(clip.channel_count());
    const double values = static_cast<double>(std::max<std::size_t>(report->values, 1));
    report->bits_per_value = 8.0 * static_cast<double>(report->bytes) / values;
    report->entropy_bits_per_value = entropy_bits(trial->log) / values;
    report->shell = shell;
    report->attempts = attempts;
    MOTION_ASSIGN_OR_RETURN(StreamInfo info, read_stream_info(trial->bytes.data(), trial->bytes.size()));
    report->step = info.step;
    MOTION_ASSIGN_OR_RETURN(Clip back, decode_stream(trial->bytes.data(), trial->bytes.size()));
    MOTION_ASSIGN_OR_RETURN(ErrorReport err, compare_clips(clip, back, report->shell));
    report->max_position_error = err.max_position_error;
    report->mean_position_error = err.mean_position_error;
    report->max_shell_error = err.max_shell_error;
  }
  return std::move(trial->bytes);
}

}  // namespace motion
