#include "stream/stream_header.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "stream/byte_reader.h"
#include "stream/byte_writer.h"
#include "stream/crc32c.h"
#include "stream/skeleton_blob.h"

namespace motion::stream {
namespace {

constexpr std::uint64_t kMaxParams = std::uint64_t{1} << 28;

std::string at(std::size_t offset) { return "stream offset " + std::to_string(offset) + ": "; }

bool known_codec(std::uint8_t c) { return c >= 1 && c <= 5; }

// The streams that may have quality layers (docs/format.md 15.3): lossy FKBC and DWT.
bool layers_allowed(const StreamHeader& h) {
  return (h.codec == CodecId::kFkbc || h.codec == CodecId::kDwt) && h.mode != CodingMode::kLossless;
}
// The streams whose chunks may be coded by coder 1: the wavelet chunks of
// lossy FKBC and DWT (15.2) and the channel chunks of every lossless stream
// (15.4). Other chunks are coder 0.
bool rans_allowed(const StreamHeader& h) { return h.mode == CodingMode::kLossless || layers_allowed(h); }

// The layer table after `levels` (docs/format.md 15.3): layers, their steps, the error table.
Status read_layer_table(ByteReader& r, StreamHeader* h) {
  const std::size_t layers_at = r.offset();
  h->layers = r.u8();
  if (!r.ok()) return r.status();
  if (h->layers < 1 || h->layers > kMaxLayers) {
    return Status(ErrorCode::kCorrupt, at(layers_at) + "layer count " + std::to_string(h->layers) + " is outside 1.." +
                                           std::to_string(kMaxLayers));
  }
  for (int q = 0; q < h->layers; ++q) {
    const std::size_t step_at = r.offset();
    const std::uint64_t step = r.count(kMaxLayerStep, "layer step");
    if (!r.ok()) return r.status();
    if (step < 1 || (q > 0 && step >= h->layer_steps.back())) {
      return Status(ErrorCode::kCorrupt, at(step_at) + "layer " + std::to_string(q) + "'s step " +
                                             std::to_string(step) + " is not below the previous layer's and >= 1");
    }
    h->layer_steps.push_back(static_cast<std::uint32_t>(step));
  }
  const std::size_t cells = (std::size_t{h->levels} + 1) * h->layers * 2;
  if (r.remaining() < cells * 4) {
    return Status(ErrorCode::kTruncated,
                  at(r.offset()) + "truncated: the layer error table needs " + std::to_string(cells * 4) + " bytes");
  }
  for (std::size_t i = 0; i < cells; ++i) {
    const std::size_t value_at = r.offset();
    const float v = r.f32();
    if (!std::isfinite(v) || v < 0) {
      return Status(ErrorCode::kCorrupt, at(value_at) + "bad layer error " + std::to_string(v));
    }
    h->layer_errors.push_back(v);
  }
  return r.status();
}

}  // namespace

std::vector<std::uint8_t> write_stream(StreamHeader& h, const std::vector<std::vector<std::uint8_t>>& chunks) {
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    h.chunks[i].size = static_cast<std::uint32_t>(chunks[i].size());
    h.chunks[i].crc = crc32c(chunks[i].data(), chunks[i].size());
  }
  for (const ChunkEntry& c : h.chunks) {
    if ((c.coder != kCoderRange || c.layer != 0) && h.version < 2) h.version = 2;
  }
  const bool layered = !h.layer_steps.empty();
  if (layered) h.layers = static_cast<std::uint8_t>(h.layer_steps.size());
  if (layered && h.version < 2) h.version = 2;
  ByteWriter w;
  for (std::uint8_t b : kStreamMagic) w.u8(b);
  w.u8(h.version);
  w.u8(static_cast<std::uint8_t>(h.codec));
  w.u16(layered ? kFlagLayers : 0);  // flags
  w.u32(0);                          // header size, patched below
  w.u8(static_cast<std::uint8_t>(h.mode));
  w.u8(static_cast<std::uint8_t>(h.position_rule));
  w.f64(h.step);
  w.f64(h.max_error);
  w.f64(h.shell);
  w.f64(h.lambda);
  w.varint(h.frames);
  w.f64(h.frame_time);
  w.varint(h.segment_frames);
  w.u8(h.levels);
  if (layered) {
    w.u8(h.layers);
    for (std::uint32_t step : h.layer_steps) w.varint(step);
    const std::size_t cells = (std::size_t{h.levels} + 1) * h.layers * 2;
    for (std::size_t i = 0; i < cells; ++i) w.f32(h.layer_errors.size() == cells ? h.layer_errors[i] : 0.0f);
  }
  const std::vector<std::uint8_t> skeleton = write_skeleton_blob(h.skeleton);
  w.varint(skeleton.size());
  w.bytes(skeleton);
  w.varint(h.params.size());
  w.bytes(h.params);
  w.varint(h.chunks.size());
  for (const ChunkEntry& c : h.chunks) {
    w.varint(c.first_frame);
    w.varint(c.frames);
    w.u8(c.level);
    if (h.version >= 2) w.u8(static_cast<std::uint8_t>((c.coder << 4) | (c.layer & 0x0F)));
    w.varint(c.size);
    w.u32(c.crc);
  }
  w.patch_u32(8, static_cast<std::uint32_t>(w.size() + 4));
  w.u32(crc32c(w.data().data(), w.size()));
  h.header_size = w.size();
  std::uint64_t offset = h.header_size;
  for (ChunkEntry& c : h.chunks) {
    c.offset = offset;
    offset += c.size;
  }
  for (const auto& c : chunks) w.bytes(c);
  return w.take();
}

StatusOr<std::size_t> read_header_size(const std::uint8_t* data, std::size_t size) {
  if (size < 4 || std::memcmp(data, kStreamMagic, 4) != 0) {
    return Status(ErrorCode::kBadMagic, "stream offset 0: not a motion value (bad magic)");
  }
  if (size < kPrefixSize)
    return Status(ErrorCode::kTruncated, at(size) + "truncated: the header prefix needs 12 bytes");
  if (data[4] == 0 || data[4] > kFormatVersion) {
    return Status(ErrorCode::kBadVersion, at(4) + "format version " + std::to_string(data[4]) +
                                              " is not supported (this build reads 1.." +
                                              std::to_string(kFormatVersion) + ")");
  }
  if (!known_codec(data[5])) return Status(ErrorCode::kCorrupt, at(5) + "unknown codec id " + std::to_string(data[5]));
  const std::uint32_t header_size = static_cast<std::uint32_t>(data[8]) | (static_cast<std::uint32_t>(data[9]) << 8) |
                                    (static_cast<std::uint32_t>(data[10]) << 16) |
                                    (static_cast<std::uint32_t>(data[11]) << 24);
  if (header_size < kPrefixSize + 4)
    return Status(ErrorCode::kCorrupt, at(8) + "header size " + std::to_string(header_size) + " is too small");
  return static_cast<std::size_t>(header_size);
}

StatusOr<StreamHeader> parse_stream_header(const std::uint8_t* data, std::size_t size) {
  MOTION_ASSIGN_OR_RETURN(std::size_t header_size, read_header_size(data, size));
  if (size < header_size) {
    return Status(ErrorCode::kTruncated, at(size) + "truncated: the header declares " + std::to_string(header_size) +
                                             " bytes, " + std::to_string(size) + " present");
  }
  const std::size_t crc_at = header_size - 4;
  const std::uint32_t stored =
      static_cast<std::uint32_t>(data[crc_at]) | (static_cast<std::uint32_t>(data[crc_at + 1]) << 8) |
      (static_cast<std::uint32_t>(data[crc_at + 2]) << 16) | (static_cast<std::uint32_t>(data[crc_at + 3]) << 24);
  if (crc32c(data, crc_at) != stored) return Status(ErrorCode::kChecksum, at(crc_at) + "header checksum mismatch");

  StreamHeader h;
  h.version = data[4];  // read_header_size checked 1..kFormatVersion
  h.codec = static_cast<CodecId>(data[5]);
  const std::uint16_t flags = static_cast<std::uint16_t>(data[6] | (data[7] << 8));
  const std::uint16_t known = h.version >= 2 ? kFlagLayers : 0;
  if ((flags & ~known) != 0) return Status(ErrorCode::kCorrupt, at(6) + "unknown header flags");
  ByteReader r(data + kPrefixSize, crc_at - kPrefixSize, kPrefixSize);
  const std::uint8_t mode = r.u8();
  const std::uint8_t rule = r.u8();
  h.step = r.f64();
  h.max_error = r.f64();
  h.shell = r.f64();
  h.lambda = r.f64();
  const std::size_t frames_at = r.offset();
  h.frames = static_cast<std::uint32_t>(r.count(kMaxFrames, "frame count"));
  h.frame_time = r.f64();
  h.segment_frames = static_cast<std::uint32_t>(r.count(kMaxFrames, "segment length"));
  h.levels = r.u8();
  if (!r.ok()) return r.status();
  if (mode > 2) return Status(ErrorCode::kCorrupt, at(kPrefixSize) + "unknown coding mode " + std::to_string(mode));
  if (rule > 1)
    return Status(ErrorCode::kCorrupt, at(kPrefixSize + 1) + "unknown position rule " + std::to_string(rule));
  h.mode = static_cast<CodingMode>(mode);
  h.position_rule = static_cast<PositionRule>(rule);
  if ((flags & kFlagLayers) != 0) {
    if (!layers_allowed(h)) {
      return Status(ErrorCode::kCorrupt, at(6) + "quality layers are used only by lossy FKBC and DWT streams");
    }
    MOTION_RETURN_IF_ERROR(read_layer_table(r, &h));
  }
  if (h.frames < 1) return Status(ErrorCode::kCorrupt, at(frames_at) + "a stream needs at least one frame");
  if (!(h.frame_time > 0) || !std::isfinite(h.frame_time))
    return Status(ErrorCode::kCorrupt, at(frames_at) + "bad frame time");
  for (double v : {h.step, h.max_error, h.shell, h.lambda}) {
    if (!std::isfinite(v) || v < 0) return Status(ErrorCode::kCorrupt, at(kPrefixSize + 2) + "bad coding parameter");
  }
  h.skeleton_section_offset = r.offset();
  const std::uint64_t skeleton_size = r.count(r.remaining(), "skeleton section size");
  const std::size_t skeleton_at = r.offset();  // the section's first byte: its offsets count from here
  const std::uint8_t* skeleton = r.skip(static_cast<std::size_t>(skeleton_size), "the skeleton section");
  if (!r.ok()) return r.status();
  MOTION_ASSIGN_OR_RETURN(h.skeleton,
                          read_skeleton_blob(skeleton, static_cast<std::size_t>(skeleton_size), skeleton_at));
  h.skeleton_section_bytes = r.offset() - h.skeleton_section_offset;
  const std::uint64_t params_size = r.count(std::min<std::uint64_t>(r.remaining(), kMaxParams), "parameter block size");
  h.params_offset = r.offset();
  const std::uint8_t* params = r.skip(static_cast<std::size_t>(params_size), "the parameter block");
  if (!r.ok()) return r.status();
  h.params.assign(params, params + params_size);
  // Each index entry takes at least 8 bytes: a count beyond that is not backed by data.
  const std::uint64_t chunk_count = r.count(r.remaining() / 8, "chunk count");
  if (!r.ok()) return r.status();
  h.chunks.resize(static_cast<std::size_t>(chunk_count));
  std::uint64_t offset = header_size;
  const bool keyed = h.version >= 2;  // version 2's entries carry a key byte after the level
  for (ChunkEntry& c : h.chunks) {
    const std::size_t entry_at = r.offset();
    c.first_frame = static_cast<std::uint32_t>(r.count(kMaxFrames, "chunk first frame"));
    c.frames = static_cast<std::uint32_t>(r.count(kMaxFrames, "chunk frame count"));
    c.level = r.u8();
    const std::size_t key_at = r.offset();
    const std::uint8_t key = keyed ? r.u8() : 0;
    c.size = static_cast<std::uint32_t>(r.count(0xFFFFFFFFu, "chunk size"));
    c.crc = r.u32();
    if (!r.ok()) return r.status();
    c.layer = key & 0x0F;
    c.coder = static_cast<std::uint8_t>(key >> 4);
    const std::string index = "chunk " + std::to_string(&c - h.chunks.data());
    if (c.layer >= h.layers) {
      return Status(ErrorCode::kCorrupt, at(key_at) + index + ": layer " + std::to_string(c.layer) +
                                             " is beyond the stream's " + std::to_string(h.layers) + " layer" +
                                             (h.layers == 1 ? "" : "s"));
    }
    if (c.coder > kCoderRans)
      return Status(ErrorCode::kCorrupt, at(key_at) + index + ": unknown coder id " + std::to_string(c.coder));
    if (c.coder == kCoderRans && !rans_allowed(h)) {
      return Status(
          ErrorCode::kCorrupt,
          at(key_at) + index +
              ": coder 1 (rANS) is used only by lossless chunks and the wavelet chunks of lossy FKBC and DWT");
    }
    if (c.frames == 0 || std::uint64_t{c.first_frame} + c.frames > h.frames) {
      return Status(ErrorCode::kCorrupt, at(entry_at) + "chunk frames " + std::to_string(c.first_frame) + "+" +
                                             std::to_string(c.frames) + " exceed the stream's " +
                                             std::to_string(h.frames));
    }
    if (c.level > h.levels) return Status(ErrorCode::kCorrupt, at(entry_at) + "chunk level beyond the stream's levels");
    c.offset = offset;
    offset += c.size;
  }
  if (r.remaining() != 0) return Status(ErrorCode::kCorrupt, at(r.offset()) + "unexpected bytes after the chunk index");
  // The chunks of each level cover the frames once, in order; and no chunk
  // claims more values than its bytes can carry (a coded value takes at least
  // one binary decision, >= 0.011 bits), so no claim sizes an allocation by itself.
  const std::uint64_t per_frame = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(h.skeleton.channel_count()));
  // Per (level, layer): the next frame its chunks must start at.
  std::vector<std::uint32_t> next((static_cast<std::size_t>(h.levels) + 1) * h.layers, 0);
  for (std::size_t i = 0; i < h.chunks.size(); ++i) {
    const ChunkEntry& c = h.chunks[i];
    if (std::uint64_t{c.frames} * per_frame > 728 * std::uint64_t{c.size} + 65536) {
      return Status(ErrorCode::kCorrupt, at(header_size) + "chunk " + std::to_string(i) + " claims " +
                                             std::to_string(c.frames) + " frames, more than its " +
                                             std::to_string(c.size) + " bytes can hold");
    }
    std::uint32_t& n = next[layer_cell(h, c.level, c.layer)];
    if (c.first_frame != n) {
      return Status(ErrorCode::kCorrupt,
                    at(header_size) + "chunk " + std::to_string(i) + " (level " + std::to_string(c.level) +
                        (h.layers > 1 ? ", layer " + std::to_string(c.layer) : "") + ") starts at frame " +
                        std::to_string(c.first_frame) + ", expected " + std::to_string(n));
    }
    n = c.first_frame + c.frames;
  }
  for (std::size_t l = 0; l < next.size(); ++l) {
    if (next[l] != h.frames) {
      const std::size_t level = l / h.layers;
      const std::size_t layer = l % h.layers;
      return Status(ErrorCode::kCorrupt, at(header_size) + "the chunks of level " + std::to_string(level) +
                                             (h.layers > 1 ? ", layer " + std::to_string(layer) : "") +
                                             " cover frames 0.." + std::to_string(next[l]) + " of " +
                                             std::to_string(h.frames));
    }
  }
  h.header_size = header_size;
  return h;
}

Status verify_chunk(const StreamHeader& h, std::size_t index, const std::uint8_t* data, std::size_t size) {
  const ChunkEntry& c = h.chunks[index];
  if (size < c.size) {
    return Status(ErrorCode::kTruncated, at(c.offset + size) + "truncated: chunk " + std::to_string(index) + " needs " +
                                             std::to_string(c.size) + " bytes, " + std::to_string(size) + " present");
  }
  if (crc32c(data, c.size) != c.crc) {
    return Status(ErrorCode::kChecksum, at(c.offset) + "chunk " + std::to_string(index) + " (frames " +
                                            std::to_string(c.first_frame) + ".." +
                                            std::to_string(c.first_frame + c.frames - 1) + ") checksum mismatch");
  }
  return Status();
}

ByteReader params_reader(const StreamHeader& h) {
  return ByteReader(h.params.data(), h.params.size(), h.params_offset);
}

Status params_error(const StreamHeader& h, const std::string& codec, const std::string& what) {
  const std::string prefix = "stream offset ";
  const std::string label = codec + " parameters: ";
  if (what.rfind(prefix, 0) == 0) {
    const std::size_t colon = what.find(": ");
    if (colon != std::string::npos)
      return Status(ErrorCode::kCorrupt, what.substr(0, colon + 2) + label + what.substr(colon + 2));
  }
  return Status(ErrorCode::kCorrupt, prefix + std::to_string(h.params_offset) + ": " + label + what);
}

}  // namespace motion::stream
