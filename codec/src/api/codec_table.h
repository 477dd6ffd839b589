// Internal: the codec table. Every codec is one entry: its name, what its
// streams are like, and the operations of its encoder and decoder. Dispatch
// by CodecId goes through find_codec and nowhere else; adding a codec means
// one folder under codecs/ and one entry in codec_table.cc
// (docs/architecture.md, "The codec table").
//
// Lossless streams of every codec are the channel coder's (SPBLF lossless
// under the codec's own id): the table's operations are those of its lossy
// modes, and lossless_* below say how a lossless stream is read and written.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "codecs/encoded_stream.h"
#include "codecs/fkbc/fkbc_model.h"
#include "codecs/ikbp/ikbp_settings.h"
#include "core/encoder_side.h"
#include "motion/skeleton.h"
#include "motion/status.h"
#include "motion/wire_ids.h"
#include "progressive/progressive_decoder.h"
#include "stream/stream_header.h"

namespace motion::codecs {

// What an encode needs beyond the header (FKBC's constraints, IKBP's revision-2 choices).
struct EncodeExtras {
  RoiSpec roi;
  bool fk_compensation = true;
  IkbpSettings ikbp;
  bool favour_speed = false;  // EncodeOptions::favour_speed
  // The lossless stream a max-error encode falls back to: coder 0 only unless
  // favour_speed (lossy encodes keep their bytes; docs/format.md 15.4).
  bool lossless_fallback = false;
};

// The tips of the end effectors that a codec codes by position, read from
// each chunk's head (lossy IKBP).
struct TipOps {
  StatusOr<std::vector<int>> (*nodes)(const stream::StreamHeader& h);
  StatusOr<std::size_t> (*head_size)(const stream::StreamHeader& h, std::size_t index, const std::uint8_t* data,
                                     std::size_t size);
  // The first `frames` frames of chunk `index` (decode_ikbp_tips).
  StatusOr<std::vector<std::vector<Eigen::Vector3d>>> (*decode)(const stream::StreamHeader& h, std::size_t index,
                                                                const std::uint8_t* data, std::size_t size, int frames);
};

struct CodecEntry {
  CodecId id;
  const char* name;   // as the command line and SQL spell it: "spblf", ...
  const char* label;  // as messages name it: "SPBLF", ...
  bool wavelet;       // lossy streams use the progressive structure (levels)
  bool roi;           // takes ROI joints and frames
  bool lambda;        // takes an IK damping (and stores it in the header)

  // Encoder (lossy modes; `exponents` null: the codec's default step plan).
  StatusOr<EncodedStream> (*encode)(const Clip& clip, stream::StreamHeader header, const EncodeExtras& extras,
                                    const std::vector<int>* exponents);
  // The default step exponents and their owners (the max-error search).
  StepPlan (*step_plan)(const Clip& clip, const stream::StreamHeader& header);

  // Decoder: one chunk of a non-progressive stream into its frames' rows, or
  // (wavelet codecs) the progressive decoder of a stream.
  Status (*decode_chunk)(const stream::StreamHeader& h, std::size_t index, const std::uint8_t* data, std::size_t size,
                         double* rows);
  StatusOr<ProgressiveCodec> (*progressive)(const stream::StreamHeader& h);
  const TipOps* tips;  // null: no chunk heads
};

// The entry of `id`, or null (an id no build of this version knows).
const CodecEntry* find_codec(CodecId id);
// The entry named `name` ("spblf", ...), or null.
const CodecEntry* find_codec_named(const char* name);
// Every entry, in CodecId order.
const std::vector<CodecEntry>& codec_table();

// How a stream of this codec and mode is encoded and decoded.
StatusOr<EncodedStream> encode_with(const CodecEntry& codec, const Clip& clip, stream::StreamHeader header,
                                    const EncodeExtras& extras, const std::vector<int>* exponents);
Status decode_chunk_with(const CodecEntry& codec, const stream::StreamHeader& h, std::size_t index,
                         const std::uint8_t* data, std::size_t size, double* rows);
// Whether a stream uses the progressive structure (lossy FKBC or DWT).
bool is_progressive(const stream::StreamHeader& h);
// The tip operations of a stream (lossy IKBP), or null.
const TipOps* stream_tips(const stream::StreamHeader& h);

}  // namespace motion::codecs
