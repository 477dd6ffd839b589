// Decoding streams: header info, whole clips, frame ranges, trajectories.
#include <algorithm>
#include <cstdint>
#include <limits>

#include "api/codec_table.h"
#include "api/subsample.h"
#include "core/work_budget.h"
#include "motion/codec.h"
#include "motion/kinematics.h"
#include "stream/stream_header.h"
#include "transcode/reencode.h"

namespace motion {
namespace {

Status decode_chunk(const stream::StreamHeader& h, std::size_t index, const std::uint8_t* data, std::size_t size,
                    double* rows) {
  // parse_stream_header accepts only the ids of the table.
  return codecs::decode_chunk_with(*codecs::find_codec(h.codec), h, index, data, size, rows);
}

// "decoding frames a..b" (" at level L"): names a decode in a kLimit message.
std::string decoding_what(int from, int to, int level) {
  return "decoding frames " + std::to_string(from) + ".." + std::to_string(to) +
         (level > 0 ? " at level " + std::to_string(level) : "");
}

Status check_range(int frames, int from, int to) {
  if (from < 0 || to < from || to >= frames) {
    return Status(ErrorCode::kInvalidArgument, "frame range " + std::to_string(from) + ".." + std::to_string(to) +
                                                   " is outside the clip's frames 0.." + std::to_string(frames - 1));
  }
  return Status();
}

// Fails when chunk `index` starts beyond the `size` bytes at hand.
Status chunk_starts_inside(const stream::StreamHeader& h, std::size_t size, std::size_t index) {
  const stream::ChunkEntry& c = h.chunks[index];
  if (c.offset <= size) return Status();
  return Status(ErrorCode::kTruncated, "stream offset " + std::to_string(size) + ": truncated: chunk " +
                                           std::to_string(index) + " starts at " + std::to_string(c.offset));
}

// Chunk `index`'s bytes, checked against the index (present, CRC).
StatusOr<std::pair<const std::uint8_t*, std::size_t>> checked_chunk(const stream::StreamHeader& h,
                                                                    const std::uint8_t* data, std::size_t size,
                                                                    std::size_t index) {
  const stream::ChunkEntry& c = h.chunks[index];
  MOTION_RETURN_IF_ERROR(chunk_starts_inside(h, size, index));
  MOTION_RETURN_IF_ERROR(stream::verify_chunk(h, index, data + c.offset, size - static_cast<std::size_t>(c.offset)));
  return std::pair<const std::uint8_t*, std::size_t>(data + c.offset, c.size);
}

// The chunks of levels lowest..highest whose frames meet [from, to], in
// stream order: the one rule for which chunks a read needs, over the header's
// index (the decoders, trajectory_reads) and StreamInfo's (needed_chunks).
template <typename Chunk>
std::vector<std::size_t> chunks_meeting(const std::vector<Chunk>& chunks, int lowest, int highest, int from, int to,
                                        int layer = kFullQuality) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    const Chunk& c = chunks[i];
    const auto first = static_cast<std::int64_t>(c.first_frame);
    const std::int64_t last = first + static_cast<std::int64_t>(c.frames) - 1;
    const int level = static_cast<int>(c.level);
    if (level >= lowest && level <= highest && static_cast<int>(c.layer) <= layer && last >= from && first <= to)
      out.push_back(i);
  }
  return out;
}

Status check_layer(int layer) {
  if (layer >= 0) return Status();
  return Status(ErrorCode::kInvalidArgument, "layer " + std::to_string(layer) + " is negative");
}

// The chunks a full-rate decode of frames [from, to] reads, in stream order:
// every level of the covering segments of a progressive stream, the covering
// (level-0) chunks of the others.
std::vector<std::size_t> full_rate_chunks(const stream::StreamHeader& h, int from, int to) {
  return chunks_meeting(h.chunks, 0, codecs::is_progressive(h) ? static_cast<int>(h.levels) : 0, from, to);
}

// The chunks of a non-progressive stream that cover [from, to], each checked against its CRC.
StatusOr<std::vector<std::size_t>> covering_chunks(const stream::StreamHeader& h, const std::uint8_t* data,
                                                   std::size_t size, int from, int to) {
  std::vector<std::size_t> out = full_rate_chunks(h, from, to);
  for (std::size_t i : out) MOTION_RETURN_IF_ERROR(checked_chunk(h, data, size, i).status());
  return out;
}

// After checking the arguments of a trajectory: the tip index of `node` when
// decode_trajectory reads it from the chunk heads, else -1.
StatusOr<int> trajectory_tip(const stream::StreamHeader& h, int node, int from, int to) {
  MOTION_RETURN_IF_ERROR(check_range(static_cast<int>(h.frames), from, to));
  if (node < 0 || node >= h.skeleton.node_count()) {
    return Status(ErrorCode::kInvalidArgument, "no joint with index " + std::to_string(node));
  }
  const codecs::TipOps* ops = codecs::stream_tips(h);
  if (!ops) return -1;
  MOTION_ASSIGN_OR_RETURN(const std::vector<int> tips, ops->nodes(h));
  for (std::size_t t = 0; t < tips.size(); ++t) {
    if (tips[t] == node) return static_cast<int>(t);
  }
  return -1;
}

// IKBP codes its end effectors' tips directly: read them from the chunk heads
// alone (each checked by its own CRC; the rest of a chunk may be absent).
StatusOr<std::vector<Eigen::Vector3d>> tip_trajectory(const stream::StreamHeader& h, const std::uint8_t* data,
                                                      std::size_t size, int tip, int from, int to) {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i : full_rate_chunks(h, from, to)) {
    const stream::ChunkEntry& c = h.chunks[i];
    MOTION_RETURN_IF_ERROR(chunk_starts_inside(h, size, i));
    const std::size_t available = std::min<std::size_t>(c.size, size - static_cast<std::size_t>(c.offset));
    const int first = static_cast<int>(c.first_frame);
    // The tips are decoded in frame order: those after `to` are not needed.
    MOTION_ASSIGN_OR_RETURN(const std::vector<std::vector<Eigen::Vector3d>> tips,
                            codecs::stream_tips(h)->decode(h, i, data + c.offset, available, to - first + 1));
    for (int f = std::max(first, from); f <= std::min(first + static_cast<int>(c.frames) - 1, to); ++f) {
      out.push_back(tips[static_cast<std::size_t>(f - first)][static_cast<std::size_t>(tip)]);
    }
  }
  if (out.size() != static_cast<std::size_t>(to - from + 1)) {
    return Status(ErrorCode::kCorrupt,
                  "stream offset " + std::to_string(h.header_size) + ": the chunk index does not cover the range");
  }
  return out;
}

StatusOr<codecs::ProgressiveCodec> progressive_codec(const stream::StreamHeader& h) {
  MOTION_RETURN_IF_ERROR(codecs::check_progressive_index(h));
  return codecs::find_codec(h.codec)->progressive(h);
}

// Frames k x 2^level of [from, to] from the segments that cover them, reading
// the chunks of levels >= `level` only.
StatusOr<Clip> decode_progressive(const stream::StreamHeader& h, const std::uint8_t* data, std::size_t size, int level,
                                  int from, int to, int layer = kFullQuality) {
  MOTION_ASSIGN_OR_RETURN(codecs::ProgressiveCodec codec, progressive_codec(h));
  const int stride = 1 << level;
  const int seg = static_cast<int>(h.segment_frames);
  Clip clip;
  clip.skeleton = h.skeleton;
  clip.frame_time = h.frame_time * stride;
  clip.position_rule = h.position_rule;
  const std::size_t channels = static_cast<std::size_t>(clip.channel_count());
  MOTION_RETURN_IF_ERROR(
      core::check_decoded_values(std::uint64_t{channels} * static_cast<std::uint64_t>((to - from) / stride + 1 + seg),
                                 decoding_what(from, to, level)));
  std::vector<double> rows;
  for (int s = from / seg; s <= to / seg; ++s) {
    MOTION_RETURN_IF_ERROR(core::poll_interrupt(core::kPollEvery));
    MOTION_ASSIGN_OR_RETURN(std::vector<std::vector<double>> signals,
                            codecs::decode_progressive_segment(h, codec.setup, s, level, layer, [&](int l, int q) {
                              return checked_chunk(h, data, size, codecs::progressive_chunk(h, s, l, q));
                            }));
    // Frames of this segment at `level`; a clip without channels has no signals to count them.
    const int n = signals.empty() ? (std::min(seg, static_cast<int>(h.frames) - s * seg) + stride - 1) / stride
                                  : static_cast<int>(signals[0].size());
    rows.assign(static_cast<std::size_t>(n) * channels, 0.0);
    MOTION_RETURN_IF_ERROR(codec.to_rows(signals, n, rows.data()));
    for (int k = 0; k < n; ++k) {
      const int f = s * seg + k * stride;
      if (f < from || f > to) continue;
      clip.values.insert(clip.values.end(),
                         rows.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(k) * channels),
                         rows.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(k + 1) * channels));
      ++clip.frames;
    }
  }
  return clip;
}

}  // namespace

const char* codec_name(CodecId codec) {
  const codecs::CodecEntry* c = codecs::find_codec(codec);
  return c ? c->name : "unknown";
}

bool parse_codec_name(const std::string& name, CodecId* out) {
  const codecs::CodecEntry* c = codecs::find_codec_named(name.c_str());
  if (c) *out = c->id;
  return c != nullptr;
}

const char* mode_name(CodingMode mode) {
  switch (mode) {
    case CodingMode::kLossless: return "lossless";
    case CodingMode::kStep: return "step";
    case CodingMode::kMaxError: return "max_error";
  }
  return "unknown";
}

StatusOr<StreamInfo> read_stream_info(const std::uint8_t* data, std::size_t size) {
  MOTION_ASSIGN_OR_RETURN(stream::StreamHeader h, stream::parse_stream_header(data, size));
  StreamInfo info;
  info.format_version = h.version;
  info.codec = h.codec;
  info.mode = h.mode;
  info.frames = static_cast<int>(h.frames);
  info.frame_time = h.frame_time;
  info.segment_frames = static_cast<int>(h.segment_frames);
  info.segments = static_cast<int>(std::count_if(
      h.chunks.begin(), h.chunks.end(), [](const stream::ChunkEntry& c) { return c.level == 0 && c.layer == 0; }));
  info.header_bytes = h.header_size;
  info.skeleton_offset = h.skeleton_section_offset;
  info.skeleton_bytes = h.skeleton_section_bytes;
  info.bytes = h.header_size;
  for (const stream::ChunkEntry& c : h.chunks) info.bytes += c.size;
  info.step = h.step;
  info.max_error = h.max_error;
  info.shell = h.shell;
  info.lambda = h.lambda;
  info.levels = h.levels;
  info.layers = h.layers;
  for (std::int64_t r : codecs::layer_ratios(h)) info.layer_steps.push_back(static_cast<int>(r));
  if (!h.layer_errors.empty()) {
    info.layer_max_error.assign(std::size_t{h.levels} + 1, std::vector<double>(h.layers, 0.0));
    info.layer_mean_error = info.layer_max_error;
    for (int l = 0; l <= h.levels; ++l) {
      for (int q = 0; q < h.layers; ++q) {
        const std::size_t cell = stream::layer_cell(h, l, q) * 2;
        info.layer_max_error[static_cast<std::size_t>(l)][static_cast<std::size_t>(q)] =
            static_cast<double>(h.layer_errors[cell]);
        info.layer_mean_error[static_cast<std::size_t>(l)][static_cast<std::size_t>(q)] =
            static_cast<double>(h.layer_errors[cell + 1]);
      }
    }
  }
  info.position_rule = h.position_rule;
  info.skeleton = std::move(h.skeleton);
  for (const stream::ChunkEntry& c : h.chunks) {
    ChunkInfo ci;
    ci.first_frame = static_cast<int>(c.first_frame);
    ci.frames = static_cast<int>(c.frames);
    ci.level = c.level;
    ci.offset = static_cast<std::size_t>(c.offset);
    ci.size = c.size;
    ci.coder = c.coder;
    ci.layer = c.layer;
    info.chunks.push_back(ci);
  }
  for (int level = 0; level <= info.levels; ++level) {
    std::vector<std::size_t> per_layer;
    for (int q = 0; q < info.layers; ++q) {
      std::size_t bytes = info.header_bytes;
      for (int i : needed_chunks(info, level, 0, info.frames - 1, q))
        bytes += info.chunks[static_cast<std::size_t>(i)].size;
      per_layer.push_back(bytes);
    }
    info.level_bytes.push_back(per_layer.back());
    info.layer_bytes.push_back(std::move(per_layer));
  }
  return info;
}

Status check_chunks(const std::uint8_t* data, std::size_t size, const std::vector<int>& chunks) {
  MOTION_ASSIGN_OR_RETURN(stream::StreamHeader h, stream::parse_stream_header(data, size));
  for (int i : chunks) {
    if (i < 0 || static_cast<std::size_t>(i) >= h.chunks.size()) {
      return Status(ErrorCode::kInvalidArgument,
                    "no chunk " + std::to_string(i) + " in a stream of " + std::to_string(h.chunks.size()));
    }
    MOTION_RETURN_IF_ERROR(checked_chunk(h, data, size, static_cast<std::size_t>(i)).status());
  }
  return Status();
}

std::vector<int> needed_chunks(const StreamInfo& info, int level, int from, int to, int layer) {
  const int lowest = std::min(std::max(level, 0), info.levels);
  std::vector<int> out;
  for (std::size_t i :
       chunks_meeting(info.chunks, lowest, std::numeric_limits<int>::max(), from, to, std::max(layer, 0))) {
    out.push_back(static_cast<int>(i));
  }
  return out;
}

int max_preview_level(const StreamInfo& info) {
  // A progressive stream offers its own levels, none above them (K may be 0).
  const codecs::CodecEntry* codec = codecs::find_codec(info.codec);
  if (info.levels > 0 || (codec && codec->wavelet && info.mode != CodingMode::kLossless)) return info.levels;
  int level = 0;
  while (level < 30 && (std::int64_t{2} << level) <= info.frames) ++level;
  return level;
}

namespace {

StatusOr<Clip> decode_range(const stream::StreamHeader& h, const std::uint8_t* data, std::size_t size, int from,
                            int to) {
  MOTION_RETURN_IF_ERROR(check_range(static_cast<int>(h.frames), from, to));
  if (codecs::is_progressive(h)) return decode_progressive(h, data, size, 0, from, to);
  Clip clip;
  clip.skeleton = h.skeleton;
  clip.frame_time = h.frame_time;
  clip.position_rule = h.position_rule;
  clip.frames = to - from + 1;
  const std::size_t channels = static_cast<std::size_t>(clip.channel_count());
  std::uint64_t widest = 0;  // frames of the longest chunk read
  for (std::size_t i : full_rate_chunks(h, from, to)) widest = std::max<std::uint64_t>(widest, h.chunks[i].frames);
  MOTION_RETURN_IF_ERROR(core::check_decoded_values(std::uint64_t{channels} * (std::uint64_t(clip.frames) + widest),
                                                    decoding_what(from, to, 0)));
  clip.values.assign(static_cast<std::size_t>(clip.frames) * channels, 0.0);
  std::vector<double> rows;
  int covered = 0;
  MOTION_ASSIGN_OR_RETURN(std::vector<std::size_t> chunks, covering_chunks(h, data, size, from, to));
  for (std::size_t i : chunks) {
    const stream::ChunkEntry& c = h.chunks[i];
    const int first = static_cast<int>(c.first_frame);
    const int last = first + static_cast<int>(c.frames) - 1;
    MOTION_RETURN_IF_ERROR(core::poll_interrupt(core::kPollEvery));
    rows.assign(static_cast<std::size_t>(c.frames) * channels, 0.0);
    MOTION_RETURN_IF_ERROR(decode_chunk(h, i, data + c.offset, c.size, rows.data()));
    const int a = std::max(first, from);
    const int b = std::min(last, to);
    std::copy(rows.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(a - first) * channels),
              rows.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(b - first + 1) * channels),
              clip.values.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(a - from) * channels));
    covered += b - a + 1;
  }
  if (covered != clip.frames) {
    return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(h.header_size) +
                                           ": the chunk index does not cover frames " + std::to_string(from) + ".." +
                                           std::to_string(to));
  }
  return clip;
}

}  // namespace

StatusOr<Clip> decode_stream_range(const std::uint8_t* data, std::size_t size, int from, int to) {
  MOTION_ASSIGN_OR_RETURN(stream::StreamHeader h, stream::parse_stream_header(data, size));
  return decode_range(h, data, size, from, to);
}

StatusOr<Clip> decode_stream(const std::uint8_t* data, std::size_t size) {
  MOTION_ASSIGN_OR_RETURN(stream::StreamHeader h, stream::parse_stream_header(data, size));
  return decode_range(h, data, size, 0, static_cast<int>(h.frames) - 1);
}

namespace {

Status no_level_frame(int from, int to, int level) {
  return Status(ErrorCode::kInvalidArgument, "frames " + std::to_string(from) + ".." + std::to_string(to) +
                                                 " hold no frame of level " + std::to_string(level) +
                                                 " (a multiple of " + std::to_string(1 << level) + ")");
}

Status check_level(const stream::StreamHeader& h, int level) {
  StreamInfo limits;
  limits.codec = h.codec;
  limits.mode = h.mode;
  limits.levels = h.levels;
  limits.frames = static_cast<int>(h.frames);
  const int top = max_preview_level(limits);
  if (level < 0 || level > top) {
    return Status(ErrorCode::kInvalidArgument,
                  "level " + std::to_string(level) + " is outside this stream's levels 0.." + std::to_string(top));
  }
  return Status();
}

}  // namespace

StatusOr<Clip> decode_stream_level(const std::uint8_t* data, std::size_t size, int level, int from, int to, int layer) {
  MOTION_ASSIGN_OR_RETURN(stream::StreamHeader h, stream::parse_stream_header(data, size));
  MOTION_RETURN_IF_ERROR(check_range(static_cast<int>(h.frames), from, to));
  MOTION_RETURN_IF_ERROR(check_level(h, level));
  MOTION_RETURN_IF_ERROR(check_layer(layer));
  if (codecs::is_progressive(h) && codecs::last_layer_read(h, layer) + 1 < h.layers) {
    if ((from + (1 << level) - 1) / (1 << level) * (1 << level) > to) return no_level_frame(from, to, level);
    return decode_progressive(h, data, size, level, from, to, layer);
  }
  if (level == 0) return decode_range(h, data, size, from, to);
  const int stride = 1 << level;
  if ((from + stride - 1) / stride * stride > to) return no_level_frame(from, to, level);
  if (codecs::is_progressive(h)) return decode_progressive(h, data, size, level, from, to);
  MOTION_ASSIGN_OR_RETURN(Clip clip, decode_range(h, data, size, from, to));
  return subsample_clip(clip, from, level);
}

StatusOr<std::vector<std::uint8_t>> preview_stream(const std::uint8_t* data, std::size_t size, int level, int layer) {
  MOTION_ASSIGN_OR_RETURN(stream::StreamHeader h, stream::parse_stream_header(data, size));
  MOTION_RETURN_IF_ERROR(check_level(h, level));
  MOTION_RETURN_IF_ERROR(check_layer(layer));
  const bool all_layers = !codecs::is_progressive(h) || codecs::last_layer_read(h, layer) + 1 >= h.layers;
  if (level == 0 && all_layers) {
    // The stream itself, byte for byte (its declared bytes, every chunk checked).
    std::size_t bytes = h.header_size;
    for (std::size_t i = 0; i < h.chunks.size(); ++i) {
      MOTION_RETURN_IF_ERROR(checked_chunk(h, data, size, i).status());
      bytes += h.chunks[i].size;
    }
    return std::vector<std::uint8_t>(data, data + bytes);
  }
  if (codecs::is_progressive(h)) {
    MOTION_RETURN_IF_ERROR(codecs::check_progressive_index(h));
    return codecs::progressive_preview(h, data, size, level, layer);
  }
  MOTION_ASSIGN_OR_RETURN(Clip clip, decode_stream_level(data, size, level, 0, static_cast<int>(h.frames) - 1));
  return encode_clip(clip, codecs::reencode_options(h));
}

StatusOr<std::vector<Eigen::Vector3d>> decode_trajectory(const std::uint8_t* data, std::size_t size, int node, int from,
                                                         int to) {
  MOTION_ASSIGN_OR_RETURN(stream::StreamHeader h, stream::parse_stream_header(data, size));
  MOTION_ASSIGN_OR_RETURN(int tip, trajectory_tip(h, node, from, to));
  if (tip >= 0) return tip_trajectory(h, data, size, tip, from, to);
  MOTION_ASSIGN_OR_RETURN(Clip clip, decode_range(h, data, size, from, to));
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(clip.frames));
  std::vector<Transform> w;
  for (int f = 0; f < clip.frames; ++f) {
    world_transforms(clip.skeleton, clip.frame(f), clip.position_rule, &w);
    out[static_cast<std::size_t>(f)] = w[static_cast<std::size_t>(node)].translation;
  }
  return out;
}

}  // namespace motion

namespace motion {

bool has_chunk_heads(CodecId codec, CodingMode mode) {
  const codecs::CodecEntry* c = codecs::find_codec(codec);
  return c && c->tips && mode != CodingMode::kLossless;
}

StatusOr<TrajectoryReads> trajectory_reads(const std::uint8_t* data, std::size_t size, int node, int from, int to) {
  MOTION_ASSIGN_OR_RETURN(stream::StreamHeader h, stream::parse_stream_header(data, size));
  MOTION_ASSIGN_OR_RETURN(int tip, trajectory_tip(h, node, from, to));
  TrajectoryReads out;
  out.heads_only = tip >= 0;
  // What decode_trajectory reads: the tips' chunks (heads), or those of a full-rate decode of the range.
  for (std::size_t i : full_rate_chunks(h, from, to)) out.chunks.push_back(static_cast<int>(i));
  return out;
}

StatusOr<std::vector<std::size_t>> chunk_head_sizes(const std::uint8_t* data, std::size_t size) {
  MOTION_ASSIGN_OR_RETURN(stream::StreamHeader h, stream::parse_stream_header(data, size));
  std::vector<std::size_t> out(h.chunks.size(), 0);
  if (!has_chunk_heads(h.codec, h.mode)) return out;
  for (std::size_t i = 0; i < h.chunks.size(); ++i) {
    MOTION_ASSIGN_OR_RETURN(auto chunk, checked_chunk(h, data, size, i));
    MOTION_ASSIGN_OR_RETURN(out[i], codecs::stream_tips(h)->head_size(h, i, chunk.first, chunk.second));
  }
  return out;
}

}  // namespace motion
