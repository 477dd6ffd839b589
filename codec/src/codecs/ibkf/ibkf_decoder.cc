// IBKF decoding: the key frames, then PCHIP between them (ibkf_model.h).
#include "codecs/ibkf/ibkf_decoder.h"

#include <memory>
#include <string>

#include "channels/channel_params.h"
#include "codecs/ibkf/ibkf_model.h"
#include "core/work_budget.h"
#include "entropy/range_decoder.h"
#include "entropy/residual_decoder.h"

namespace motion::codecs {
namespace {

using entropy::residual_bucket;

std::size_t at(int i) { return static_cast<std::size_t>(i); }

Status corrupt(std::size_t offset, const std::string& what) {
  return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(offset) + ": " + what);
}

Status truncated(std::size_t offset) {
  return Status(ErrorCode::kTruncated,
                "stream offset " + std::to_string(offset) + ": truncated: the segment's coded data ends early");
}

// Reads the gaps: keys from frame 0 until the segment's last frame.
Status decode_keys(entropy::RangeDecoder& rc, KeyModels& models, int frames, std::size_t base, std::size_t size,
                   std::vector<int>* keys) {
  keys->assign(1, 0);
  int gap_bucket = 0;
  while (keys->back() < frames - 1) {
    const std::int64_t gap = entropy::decode_residual(rc, models.gap[gap_bucket]);
    if (rc.overrun()) return truncated(base + size);
    if (gap < 0 || gap > frames - 2 - keys->back()) {
      return corrupt(base, "key-frame gap " + std::to_string(gap) + " after frame " + std::to_string(keys->back()) +
                               " leaves the segment's " + std::to_string(frames) + " frames");
    }
    keys->push_back(keys->back() + static_cast<int>(gap) + 1);
    gap_bucket = residual_bucket(gap);
  }
  return Status();
}

struct LossyChunk {
  ChannelSetup setup;
  int frames = 0;
  std::size_t base = 0;  // the chunk's offset in the stream
};

StatusOr<LossyChunk> lossy_chunk(const stream::StreamHeader& header, std::size_t index, std::size_t size) {
  if (header.mode == CodingMode::kLossless) {
    return Status(ErrorCode::kInvalidArgument, "a lossless IBKF stream has no key frames");
  }
  LossyChunk out;
  MOTION_ASSIGN_OR_RETURN(out.setup, channel_setup_from_params(header, "IBKF"));
  const stream::ChunkEntry& c = header.chunks[index];
  out.frames = static_cast<int>(c.frames);
  out.base = static_cast<std::size_t>(c.offset);
  if (out.frames < 1) return corrupt(out.base, "a segment of no frames");
  if (size < 4)
    return Status(ErrorCode::kTruncated, "stream offset " + std::to_string(out.base + size) + ": truncated segment");
  return out;
}

}  // namespace

Status decode_ibkf_chunk(const stream::StreamHeader& header, std::size_t index, const std::uint8_t* data,
                         std::size_t size, double* rows) {
  MOTION_ASSIGN_OR_RETURN(const LossyChunk chunk, lossy_chunk(header, index, size));
  const ChannelSetup& setup = chunk.setup;
  const int channels = setup.channels();
  const std::size_t base = chunk.base + 4;
  entropy::RangeDecoder rc(data + 4, size - 4);
  auto models = std::make_unique<KeyModels>();
  std::vector<int> keys;
  MOTION_RETURN_IF_ERROR(decode_keys(rc, *models, chunk.frames, base, size - 4, &keys));
  std::vector<std::int64_t> prev(at(channels), 0);
  std::vector<int> prev_bucket(at(channels), 0);
  for (int key : keys) {
    MOTION_RETURN_IF_ERROR(core::poll_interrupt(static_cast<std::uint64_t>(chunk.frames) / keys.size() * at(channels)));
    int frame_bucket = 0;
    double* row = rows + at(key) * at(channels);
    for (int c = 0; c < channels; ++c) {
      const int cls = setup.classes[at(c)];
      const std::int64_t r = entropy::decode_residual(rc, models->value[cls][prev_bucket[at(c)]][frame_bucket]);
      if (r > kIbkfLimit || r < -kIbkfLimit) return corrupt(base, "key value residual out of range");
      const std::int64_t v = prev[at(c)] + r;
      if (v > kIbkfLimit || v < -kIbkfLimit) return corrupt(base, "quantised key value out of range");
      row[c] = static_cast<double>(v) * setup.steps[at(c)];
      prev[at(c)] = v;
      prev_bucket[at(c)] = residual_bucket(r);
      frame_bucket = prev_bucket[at(c)];
    }
    if (rc.overrun()) return truncated(base + size - 4);
  }
  interpolate(keys, chunk.frames, channels, rows);
  if (values_checksum(rows, chunk.frames, channels, channels) != chunk_checksum(data)) {
    return Status(ErrorCode::kChecksum, "stream offset " + std::to_string(chunk.base) +
                                            ": decoded values differ from the encoder's (checksum mismatch)");
  }
  return Status();
}

StatusOr<std::vector<int>> ibkf_chunk_keys(const stream::StreamHeader& header, std::size_t index,
                                           const std::uint8_t* data, std::size_t size) {
  MOTION_ASSIGN_OR_RETURN(const LossyChunk chunk, lossy_chunk(header, index, size));
  entropy::RangeDecoder rc(data + 4, size - 4);
  auto models = std::make_unique<KeyModels>();
  std::vector<int> keys;
  MOTION_RETURN_IF_ERROR(decode_keys(rc, *models, chunk.frames, chunk.base + 4, size - 4, &keys));
  return keys;
}

}  // namespace motion::codecs
