// Encoding clips to motion streams and decoding them back.
//
//   motion::EncodeOptions opt;  opt.codec = motion::CodecId::kSpblf;  opt.mode = motion::CodingMode::kLossless;
//   motion::EncodeReport report;
//   motion::StatusOr<std::vector<std::uint8_t>> stream = motion::encode_clip(clip, opt, &report);
//   motion::StatusOr<motion::Clip> back = motion::decode_stream(stream->data(), stream->size());
//
// docs/format.md describes the stream byte by byte; docs/codecs.md the codecs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "motion/export.h"
#include "motion/skeleton.h"
#include "motion/status.h"
#include "motion/wire_ids.h"

MOTION_API_BEGIN
namespace motion {

// Default bound of kMaxError when none is given: this fraction of the skeleton height.
inline constexpr double kDefaultMaxErrorFraction = 0.001;
// Default virtual-point distance: this fraction of the skeleton height.
inline constexpr double kDefaultShellFraction = 0.02;

struct EncodeOptions {
  CodecId codec = CodecId::kIkbp;
  CodingMode mode = CodingMode::kMaxError;
  double step = 0.0;       // kStep: base step (degrees for angles, file units for positions)
  double max_error = 0.0;  // kMaxError: bound in file length units; <= 0: kDefaultMaxErrorFraction x height
  double shell = -1.0;     // kMaxError: virtual point distance; < 0: kDefaultShellFraction x height
  int segment = 0;         // frames per segment (intra frame every N); 0: the codec's default
  double lambda = -1.0;    // IKBP damping; < 0: the default
  // IKBP model revision (docs/format.md): 1 (version-1 streams) or 2 (the paper's
  // IK variables and tips, a version-2 stream); 0: the default.
  int ikbp_revision = 0;
  double ik_velocity = -1.0;      // IKBP revision 2: weight of the velocity term of the tracks (0..1); < 0: the default
  double ik_tip_velocity = -1.0;  // IKBP revision 2: the same for the tips (0: last frame); < 0: the default
  // FKBC and DWT:
  int levels = -1;                              // wavelet levels K (0..8); < 0: the default (kDefaultWaveletLevels)
  std::vector<std::string> roi_joints;          // FKBC: constraint joints (node names, End Sites as "<joint>_end")
  std::vector<std::pair<int, int>> roi_frames;  // FKBC: constraint frames, inclusive 0-based ranges
  bool fk_compensation = true;                  // FKBC: off only for the ablation
  // FKBC, DWT (lossy): code every wavelet chunk with coder 1 (static-table
  // rANS, faster to decode) rather than the smaller of coder 0 and coder 1.
  bool favour_speed = false;
  // FKBC, DWT (lossy): quality layers Q (1..16; 0: as many as layer_steps
  // gives, else 1) and their steps as multiples of the final step (strictly
  // decreasing, the last 1; empty: kDefaultLayerSteps's last Q). Q > 1 writes a
  // format version-2 stream.
  int layers = 0;
  std::vector<int> layer_steps;
};

// The quality layers the options ask for: `layers`, else as many as
// `layer_steps` gives, else 1.
inline int layer_count(const EncodeOptions& o) {
  if (o.layers > 0) return o.layers;
  return o.layer_steps.empty() ? 1 : static_cast<int>(o.layer_steps.size());
}

// The default layer steps of Q layers: the last Q of these (docs/results.md, "Quality layers").
inline constexpr int kDefaultLayerSteps[] = {16384, 4096, 1024, 256, 64, 16, 1};
// A layer beyond any stream's last: full quality.
inline constexpr int kFullQuality = 0x7FFFFFFF;

// Default wavelet levels of FKBC and DWT.
inline constexpr int kDefaultWaveletLevels = 4;
// Default segment length: about kDefaultSegmentSeconds of motion at any frame
// rate (240 frames at 30 fps, 960 at 120 fps), so that a range read spans the
// same time; for FKBC and DWT the smallest power of two at least that long and
// at least 2^levels (256 at 30 fps, 1024 at 120 fps), so that every level's
// frames are k x 2^level. Measured in docs/results.md ("Segment length").
inline constexpr double kDefaultSegmentSeconds = 8.0;
int default_segment_frames(double frame_time, bool wavelet, int levels);
// ROI max-shift of FKBC: constraint coefficients get steps 2^-shift finer.
inline constexpr int kRoiShift = 2;

struct EncodeReport {
  std::size_t bytes = 0;
  std::size_t values = 0;               // frames x channels
  double bits_per_value = 0.0;          // 8 x bytes / values
  double entropy_bits_per_value = 0.0;  // zeroth-order entropy of the coded residual symbols / values
  double max_position_error = 0.0;      // of the decoded stream against the input, joints and End Sites
  double mean_position_error = 0.0;
  double max_shell_error = 0.0;  // at the virtual points (0 when shell is 0)
  double step = 0.0;             // the base step used
  double shell = 0.0;
  int attempts = 0;  // kMaxError: encode-decode-check rounds
};

// Encodes `clip`. Fails with kInvalidArgument for bad options or kUnsupported.
StatusOr<std::vector<std::uint8_t>> encode_clip(const Clip& clip, const EncodeOptions& options,
                                                EncodeReport* report = nullptr);

// One entry of a stream's chunk index: the unit a reader fetches. A chunk
// holds one segment of frames; in progressive codecs one wavelet level of it
// (`level` K holds the approximation band of a K-level transform, level l < K
// the detail band that refines level l + 1 to level l). Chunks of non-progressive
// codecs have level 0.
struct ChunkInfo {
  int first_frame = 0;
  int frames = 0;
  int level = 0;
  std::size_t offset = 0;  // from the start of the stream
  std::size_t size = 0;
  int coder = 0;  // 0: the adaptive range coder; 1: static-table rANS (format version 2)
  int layer = 0;  // quality layer (format version 2)
};

struct StreamInfo {
  int format_version = 1;  // the stream's format version (docs/format.md)
  CodecId codec = CodecId::kSpblf;
  CodingMode mode = CodingMode::kLossless;
  int frames = 0;
  double frame_time = 0.0;
  int segment_frames = 0;
  int segments = 0;
  std::size_t bytes = 0;  // the whole stream
  std::size_t header_bytes = 0;
  // The header's skeleton section, its size varint included (docs/format.md
  // 2, 3): bytes [skeleton_offset, skeleton_offset + skeleton_bytes). The
  // library keeps one copy of each distinct section (docs/library.md).
  std::size_t skeleton_offset = 0;
  std::size_t skeleton_bytes = 0;
  double step = 0.0;
  double max_error = 0.0;
  double shell = 0.0;
  double lambda = 0.0;
  int levels = 0;
  std::vector<std::size_t> level_bytes;  // [0..max(levels,0)]: stream bytes a decode at level L reads
  // Quality layers (format version 2; 1 otherwise). layer_steps: each layer's
  // step as a multiple of the final step ({1} without layers).
  int layers = 1;
  std::vector<int> layer_steps;
  // [level][layer]: the stream bytes a decode at (level, layer) reads.
  std::vector<std::vector<std::size_t>> layer_bytes;
  // [level][layer]: the max and mean position error (joints, End Sites,
  // virtual points) of a decode at (level, layer) against the original frames
  // it stands for, as the encoder measured it; empty when the stream has no
  // layer table.
  std::vector<std::vector<double>> layer_max_error;
  std::vector<std::vector<double>> layer_mean_error;
  std::vector<ChunkInfo> chunks;  // in stream order
  PositionRule position_rule = PositionRule::kAdd;
  Skeleton skeleton;
};

// Parses and checks a stream's header (magic, version, codec, checksum, counts).
// `size` may cover only the header. Fails with kBadMagic, kBadVersion,
// kTruncated, kChecksum or kCorrupt naming the byte offset.
StatusOr<StreamInfo> read_stream_info(const std::uint8_t* data, std::size_t size);

// Decodes the whole clip.
StatusOr<Clip> decode_stream(const std::uint8_t* data, std::size_t size);

// Decodes frames [from, to] (0-based, inclusive) as a clip of their own,
// reading only the segments that cover them.
StatusOr<Clip> decode_stream_range(const std::uint8_t* data, std::size_t size, int from, int to);

// World positions of node `node` for frames [from, to]. For the end-effector
// tips of a lossy IKBP stream these are the coded tip positions, read from the
// tip streams alone without decoding the other joints; they can differ from
// forward kinematics of decode_stream's clip by the error bound's order (both
// are within it of the original). Other nodes: forward kinematics of the
// covering segments.
StatusOr<std::vector<Eigen::Vector3d>> decode_trajectory(const std::uint8_t* data, std::size_t size, int node, int from,
                                                         int to);

// What decode_trajectory reads of a stream for node `node` over frames
// [from, to]: the chunks (indices into the chunk index), whole, or, when
// `heads_only` (the tips of a lossy IKBP stream), only each chunk's head: its
// first chunk_head_sizes() bytes, checked by a CRC of their own. The other
// bytes may be absent (any content) in the buffer passed to decode_trajectory.
// `data` need hold only the header.
struct TrajectoryReads {
  std::vector<int> chunks;
  bool heads_only = false;
};
StatusOr<TrajectoryReads> trajectory_reads(const std::uint8_t* data, std::size_t size, int node, int from, int to);

// Whether the chunks of a stream of this codec and mode have heads (lossy IKBP only).
bool has_chunk_heads(CodecId codec, CodingMode mode);

// Per chunk, the size of its head (0 when the stream's chunks have none,
// has_chunk_heads). Reads and checks every chunk: `data` is the whole stream.
StatusOr<std::vector<std::size_t>> chunk_head_sizes(const std::uint8_t* data, std::size_t size);

// The chunks (indices into info.chunks) a decode at `level` and quality
// layer `layer` (beyond the last: every layer; below 0: layer 0) of frames
// [from, to] reads: those of levels >= `level` and layers <= `layer`. Together
// with the header (info.header_bytes), these are all the bytes that
// decode_stream_level needs: the other chunks' bytes may be absent (any
// content) in the buffer passed to it.
std::vector<int> needed_chunks(const StreamInfo& info, int level, int from, int to, int layer = kFullQuality);

// Checks chunks `chunks` (indices into the chunk index) of a stream against
// the header's index: each present in full and matching its CRC. `data` need
// hold only the header and those chunks. For readers that hand out stored
// bytes without decoding them. Fails as decode_stream does for a bad chunk
// ("stream offset N: chunk 3 (frames 48..63) checksum mismatch"), and with
// kInvalidArgument for an index outside the chunk index.
Status check_chunks(const std::uint8_t* data, std::size_t size, const std::vector<int>& chunks);

// Decodes at wavelet level `level` (0 = full rate): the frames f = k x 2^level
// of [from, to] (0-based, inclusive, in the clip's own frame numbers), as a
// clip with frame time x 2^level. Progressive codecs (FKBC, DWT) read their
// approximation band and the detail bands above `level` only; the others
// decode the covering segments and keep every 2^level-th frame.
// `level` in 0..max_preview_level(info). `layer`: the quality layers 0..layer
// only (a layer beyond the stream's last: full quality; negative: an error).
StatusOr<Clip> decode_stream_level(const std::uint8_t* data, std::size_t size, int level, int from, int to,
                                   int layer = kFullQuality);

// The highest level decode_stream_level accepts: the stream's wavelet level
// count for progressive codecs, otherwise floor(log2 frames).
int max_preview_level(const StreamInfo& info);

// A stream of the clip at 1/2^level of the frame rate (frames 0, 2^level, ...).
// Level 0: the stream itself, byte for byte (every chunk's CRC checked).
// Progressive codecs: the header rewritten and the chunks above `level`
// copied (no decoding). Others: decoded, subsampled and encoded again with the
// same codec (lossless streams losslessly, max-error streams at the stream's
// bound and shell, so within the bound of decode_stream_level's frames; step
// streams at the stream's step). `layer`: a progressive stream's quality
// layers 0..layer only (beyond the last: all; negative: an error); other
// streams have one layer.
StatusOr<std::vector<std::uint8_t>> preview_stream(const std::uint8_t* data, std::size_t size, int level,
                                                   int layer = kFullQuality);

// "spblf", "ikbp", ... and back.
const char* codec_name(CodecId codec);
bool parse_codec_name(const std::string& name, CodecId* out);
// "lossless", "step", "max_error".
const char* mode_name(CodingMode mode);

}  // namespace motion
MOTION_API_END
