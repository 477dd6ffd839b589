// IKBP decoding: the closed loop with residuals read from the chunk.
#include "codecs/ikbp/ikbp_decoder.h"

#include <algorithm>

#include "codecs/ikbp/ikbp_loop.h"
#include "codecs/ikbp/ikbp_model.h"
#include "codecs/ikbp/ikbp_model_v2.h"
#include "entropy/range_decoder.h"
#include "entropy/residual_decoder.h"
#include "stream/byte_reader.h"
#include "stream/chunk_framing.h"
#include "stream/crc32c.h"

namespace motion::codecs {
namespace {

// Residuals read from the chunk's streams: the tip stream, and the main
// stream (absent when only the tips are decoded).
class DecoderIO : public ResidualIO {
 public:
  DecoderIO(const TrackModel& m, const std::uint8_t* tips, std::size_t tip_size, const std::uint8_t* main,
            std::size_t main_size)
      : m_(m), tip_rc_(tips, tip_size), rc_(main, main_size) {}

  std::int64_t residual(int, int track, double, double, entropy::ResidualModel& model) override {
    const bool tip = m_.tracks[static_cast<std::size_t>(track)].kind == kTrackTip;
    const std::int64_t r = entropy::decode_residual(tip ? tip_rc_ : rc_, model);
    constexpr std::int64_t kLimit = std::int64_t{1} << 52;
    if (r > kLimit || r < -kLimit) {
      bad_ = true;
      return 0;
    }
    return r;
  }
  bool bad() const { return bad_; }
  bool overrun() const { return rc_.overrun() || tip_rc_.overrun(); }
  bool tips_overrun() const { return tip_rc_.overrun(); }

 private:
  const TrackModel& m_;
  entropy::RangeDecoder tip_rc_;
  entropy::RangeDecoder rc_;
  bool bad_ = false;
};

}  // namespace

namespace {

struct Decoding {
  TrackModel model;
  std::vector<double> steps;
};

StatusOr<Decoding> decoding_for(const stream::StreamHeader& h) {
  IkbpParams p;
  MOTION_RETURN_IF_ERROR(read_ikbp_params_any(h, &p));
  const std::vector<int>& exponents = p.exponents;
  Decoding d{ikbp_model_for(h, p), {}};
  if (Status s = check_ikbp_tips(d.model); !s.ok()) {
    return Status(s.code(), "stream offset " + std::to_string(h.params_offset) + ": " + s.message());
  }
  if (exponents.size() != d.model.tracks.size()) {
    return stream::params_error(
        h, "IKBP",
        std::to_string(exponents.size()) + " step exponents for " + std::to_string(d.model.tracks.size()) + " tracks");
  }
  if (!(h.step > 0)) return stream::params_error(h, "IKBP", "the base step must be positive");
  d.steps = track_steps(d.model, h.step, exponents);
  return d;
}

// The chunk's two range-coder streams (after the checksum).
struct Streams {
  const std::uint8_t* tips;
  std::size_t tip_size;
  const std::uint8_t* main;
  std::size_t main_size;
  std::size_t head_size;  // checksum, tip stream size, tip stream, tip CRC
};

// Reads the head of a chunk of `size` bytes (of which only the head need be
// present) and checks the tip stream's CRC.
StatusOr<Streams> split_chunk(const stream::ChunkEntry& c, const std::uint8_t* data, std::size_t size) {
  if (size < 4)
    return Status(ErrorCode::kTruncated, "stream offset " + std::to_string(c.offset + size) + ": truncated segment");
  stream::ByteReader r(data + 4, size - 4, c.offset + 4);
  const std::uint64_t tip_size = r.count(r.remaining(), "tip stream size");
  const std::uint8_t* tips = r.skip(static_cast<std::size_t>(tip_size), "the tip stream");
  const std::size_t crc_at = r.offset();
  const std::uint32_t crc = r.u32();
  if (!r.ok()) return r.status();
  if (stream::crc32c(data + 4, r.pos() - 4) != crc) {
    return Status(ErrorCode::kChecksum,
                  "stream offset " + std::to_string(crc_at) + ": the tip stream's checksum does not match");
  }
  Streams s;
  s.tips = tips;
  s.tip_size = static_cast<std::size_t>(tip_size);
  s.head_size = 4 + r.pos();
  s.main = data + s.head_size;
  s.main_size = size - s.head_size;
  return s;
}

}  // namespace

StatusOr<std::vector<int>> ikbp_tip_nodes(const stream::StreamHeader& h) {
  if (h.mode == CodingMode::kLossless) return std::vector<int>();
  MOTION_ASSIGN_OR_RETURN(Decoding d, decoding_for(h));
  return d.model.tips;
}

StatusOr<int> ikbp_tip_index(const stream::StreamHeader& h, int node) {
  MOTION_ASSIGN_OR_RETURN(std::vector<int> tips, ikbp_tip_nodes(h));
  for (std::size_t t = 0; t < tips.size(); ++t) {
    if (tips[t] == node) return static_cast<int>(t);
  }
  return -1;
}

StatusOr<std::size_t> ikbp_chunk_head_size(const stream::StreamHeader& h, std::size_t index, const std::uint8_t* data,
                                           std::size_t size) {
  MOTION_ASSIGN_OR_RETURN(Streams s, split_chunk(h.chunks[index], data, size));
  return s.head_size;
}

StatusOr<std::vector<std::vector<Eigen::Vector3d>>> decode_ikbp_tips(const stream::StreamHeader& h, std::size_t index,
                                                                     const std::uint8_t* data, std::size_t size,
                                                                     int frames) {
  const stream::ChunkEntry& c = h.chunks[index];
  MOTION_ASSIGN_OR_RETURN(Decoding d, decoding_for(h));
  MOTION_ASSIGN_OR_RETURN(Streams s, split_chunk(c, data, size));
  DecoderIO io(d.model, s.tips, s.tip_size, nullptr, 0);
  const int n = std::clamp(frames, 0, static_cast<int>(c.frames));
  std::vector<std::vector<Eigen::Vector3d>> tips = run_ikbp_tips(d.model, d.steps, n, io);
  if (io.tips_overrun()) {
    return Status(ErrorCode::kTruncated,
                  "stream offset " + std::to_string(c.offset) + ": truncated: the tip stream ends early");
  }
  if (io.bad())
    return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(c.offset) + ": residual out of range");
  return tips;
}

Status decode_ikbp_chunk(const stream::StreamHeader& h, std::size_t index, const std::uint8_t* data, std::size_t size,
                         double* rows) {
  const stream::ChunkEntry& c = h.chunks[index];
  MOTION_ASSIGN_OR_RETURN(Decoding d, decoding_for(h));
  const TrackModel& model = d.model;
  const std::vector<double>& steps = d.steps;
  MOTION_ASSIGN_OR_RETURN(Streams s, split_chunk(c, data, size));
  const std::uint32_t expected = chunk_checksum(data);
  DecoderIO io(model, s.tips, s.tip_size, s.main, s.main_size);
  ConvertedClip decoded;
  MOTION_RETURN_IF_ERROR(run_ikbp_segment(model, steps, static_cast<int>(c.frames), io, &decoded));
  if (io.overrun()) {
    return Status(ErrorCode::kTruncated, "stream offset " + std::to_string(c.offset + size) +
                                             ": truncated: the segment's coded data ends early");
  }
  if (io.bad())
    return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(c.offset) + ": residual out of range");
  if (converted_checksum(decoded) != expected) {
    return Status(ErrorCode::kChecksum, "stream offset " + std::to_string(c.offset) +
                                            ": decoded values differ from the encoder's (checksum mismatch)");
  }
  Clip seg;
  seg.skeleton = h.skeleton;
  seg.frames = static_cast<int>(c.frames);
  seg.position_rule = h.position_rule;
  MOTION_RETURN_IF_ERROR(from_converted(decoded, &seg));
  std::copy(seg.values.begin(), seg.values.end(), rows);
  return Status();
}

}  // namespace motion::codecs
