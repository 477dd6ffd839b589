// IKBP decoding: the closed loop with residuals read from the chunk.
#include "codecs/channel_coding_shared.h"
#include "codecs/ikbp.h"
#include "codecs/ikbp_shared.h"
#include "entropy/range_decoder.h"
#include "entropy/residual_decoder.h"

namespace motion::codecs {
namespace {

class DecoderIO : public ResidualIO {
 public:
  DecoderIO(const std::uint8_t* data, std::size_t size) : rc_(data, size) {}

  std::int64_t residual(int, int, double, double, entropy::ResidualModel& model) override {
    const std::int64_t r = entropy::decode_residual(rc_, model);
    constexpr std::int64_t kLimit = std::int64_t{1} << 52;
    if (r > kLimit || r < -kLimit) {
      bad_ = true;
      return 0;
    }
    return r;
  }
  bool bad() const { return bad_; }
  bool overrun() const { return rc_.overrun(); }

 private:
  entropy::RangeDecoder rc_;
  bool bad_ = false;
};

}  // namespace

Status decode_ikbp_chunk(const stream::StreamHeader& h, std::size_t index, const std::uint8_t* data, std::size_t size,
                         double* rows) {
  if (h.mode == CodingMode::kLossless) return decode_spblf_chunk(h, index, data, size, rows);
  const stream::ChunkEntry& c = h.chunks[index];
  AngleLayout layout;
  std::vector<int> exponents;
  MOTION_RETURN_IF_ERROR(read_ikbp_params(h.skeleton, h.params, &layout, &exponents));
  const IkbpModel model = make_ikbp_model(h.skeleton, layout, h.position_rule, h.lambda);
  if (exponents.size() != model.tracks.size()) {
    return Status(ErrorCode::kCorrupt, "IKBP parameters: " + std::to_string(exponents.size()) + " step exponents for " +
                                           std::to_string(model.tracks.size()) + " tracks");
  }
  if (!(h.step > 0)) return Status(ErrorCode::kCorrupt, "IKBP parameters: the base step must be positive");
  const std::vector<double> steps = ikbp_steps(model, h.step, exponents);
  if (size < 4) return Status(ErrorCode::kTruncated, "stream offset " + std::to_string(c.offset + size) + ": truncated segment");
  const std::uint32_t expected = chunk_checksum(data);
  DecoderIO io(data + 4, size - 4);
  ConvertedClip decoded;
  MOTION_RETURN_IF_ERROR(run_ikbp_segment(model, steps, static_cast<int>(c.frames), io, &decoded));
  if (io.overrun()) {
    return Status(ErrorCode::kTruncated, "stream offset " + std::to_string(c.offset + size) + ": truncated: the segment's coded data ends early");
  }
  if (io.bad()) return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(c.offset) + ": residual out of range");
  if (converted_checksum(decoded) != expected) {
    return Status(ErrorCode::kChecksum, "stream offset " + std::to_string(c.offset) + ": decoded values differ from the encoder's (checksum mismatch)");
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
