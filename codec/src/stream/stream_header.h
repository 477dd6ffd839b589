// Internal: the stream container (docs/format.md): header, chunk index, checksums.
//
//   [12-byte prefix][header body][u32 header CRC-32C][chunk 0][chunk 1]...
//
// A chunk is the unit a decoder fetches: one segment of frames (and, for
// progressive codecs, one wavelet level of it). The header lists every chunk's
// frames, level, size and CRC, so a reader can fetch exactly the chunks a
// frame range or a level needs.
#pragma once

#include <cstdint>
#include <vector>

#include "motion/skeleton.h"
#include "motion/status.h"
#include "motion/wire_ids.h"
#include "stream/byte_reader.h"

namespace motion::stream {

inline constexpr std::size_t kPrefixSize = 12;  // magic, version, codec, flags, header size
inline constexpr std::uint32_t kMaxFrames = 0x7FFFFFFF;

// Coder ids of a version-2 chunk key (bits 4-7); version-1 chunks are coder 0.
inline constexpr std::uint8_t kCoderRange = 0;  // the adaptive binary range coder (docs/format.md 5, 6)
inline constexpr std::uint8_t kCoderRans = 1;   // static-table interleaved rANS (docs/format.md 15.2)

// Version 2, the prefix's flags: bit 0, the header holds a layer table (docs/format.md 15.3).
inline constexpr std::uint16_t kFlagLayers = 1;
// Quality layers a stream may have: the chunk key's 4 layer bits.
inline constexpr int kMaxLayers = 16;
// The largest ratio of a layer's step to the final step.
inline constexpr std::uint32_t kMaxLayerStep = 1u << 16;

struct ChunkEntry {
  std::uint32_t first_frame = 0;
  std::uint32_t frames = 0;
  std::uint8_t level = 0;    // 0 for codecs without levels
  std::uint8_t coder = 0;    // version 2: the key's bits 4-7 (kCoderRange, kCoderRans)
  std::uint8_t layer = 0;    // version 2: the key's bits 0-3, quality layer (< the header's layers)
  std::uint32_t size = 0;    // bytes
  std::uint32_t crc = 0;     // CRC-32C of the chunk's bytes
  std::uint64_t offset = 0;  // from the start of the stream (derived, not stored)
};

struct StreamHeader {
  std::uint8_t version = 1;  // the prefix's format version byte, 1..kFormatVersion
  CodecId codec = CodecId::kSpblf;
  CodingMode mode = CodingMode::kLossless;
  PositionRule position_rule = PositionRule::kAdd;
  double step = 0.0;       // kStep: the base step; otherwise the step the encoder settled on
  double max_error = 0.0;  // kMaxError: the bound
  double shell = 0.0;      // kMaxError: distance of the virtual points
  double lambda = 0.0;     // IKBP damping
  std::uint32_t frames = 0;
  double frame_time = 0.0;
  std::uint32_t segment_frames = 0;
  std::uint8_t levels = 0;
  // Quality layers (version 2, lossy FKBC and DWT; docs/format.md 15.3).
  // layer_steps[q]: layer q's step as a multiple of the final step, strictly
  // decreasing (an encoder's last is 1); empty: no layer table (one layer, of
  // step 1). write_stream sets `layers` to their count. layer_errors: per
  // (level L, layer q), at [(L x layers + q) x 2], the max and the mean
  // position error of a decode at (L, q), measured by the encoder (0 if not).
  std::uint8_t layers = 1;
  std::vector<std::uint32_t> layer_steps;
  std::vector<float> layer_errors;
  Skeleton skeleton;
  std::vector<std::uint8_t> params;  // codec-specific parameters
  std::vector<ChunkEntry> chunks;
  std::size_t header_size = 0;    // derived: bytes before chunk 0
  std::size_t params_offset = 0;  // derived: where the parameter block starts in the stream
  // derived: the skeleton section with its size varint, [skeleton_section_offset, params size varint)
  std::size_t skeleton_section_offset = 0;
  std::size_t skeleton_section_bytes = 0;
};

// Serialises header and chunks; fills in sizes, CRCs and offsets. A chunk
// with a coder other than kCoderRange or a layer, and a header with layers > 1,
// need version 2: the header's version is raised to 2 then (a stream without
// them stays at the version it has). layer_errors of the wrong size are written
// as zeros.
std::vector<std::uint8_t> write_stream(StreamHeader& header, const std::vector<std::vector<std::uint8_t>>& chunks);

// The whole header's size from its first kPrefixSize bytes (checks magic and version).
StatusOr<std::size_t> read_header_size(const std::uint8_t* data, std::size_t size);

// Parses and checks the header; `size` must cover at least the header. Checks
// the header CRC, every count against the bytes that back it, and that the
// chunks cover the frames.
StatusOr<StreamHeader> parse_stream_header(const std::uint8_t* data, std::size_t size);

// A reader of the parameter block whose errors name offsets in the stream.
ByteReader params_reader(const StreamHeader& header);

// A corrupt parameter block of `codec` ("IKBP"): "stream offset N: IKBP
// parameters: what", N taken from `what` when it starts with "stream offset N: "
// (a ByteReader's message), else the block's start.
Status params_error(const StreamHeader& header, const std::string& codec, const std::string& what);

// The index of (level, layer) in layer_errors / 2: level x layers + layer.
inline std::size_t layer_cell(const StreamHeader& h, int level, int layer) {
  return static_cast<std::size_t>(level) * h.layers + static_cast<std::size_t>(layer);
}

// Checks a chunk's bytes against the index (size and CRC).
Status verify_chunk(const StreamHeader& header, std::size_t index, const std::uint8_t* data, std::size_t size);

}  // namespace motion::stream
