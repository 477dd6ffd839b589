#include "progressive/progressive_encoder.h"

#include <algorithm>

#include "core/work_budget.h"
#include "wavelet/band_encoder.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

}  // namespace

Status encode_progressive(int total_frames, const ProgressiveSetup& setup, stream::StreamHeader& header,
                          ProgressiveSource& source, EncodedStream& out, bool favour_speed) {
  const int seg = static_cast<int>(header.segment_frames);
  const int levels = header.levels;
  const int segments = (total_frames + seg - 1) / seg;
  // chunks[level][segment]
  std::vector<std::vector<CodedChunk>> chunks(at(levels + 1), std::vector<CodedChunk>(at(segments)));
  for (int s = 0; s < segments; ++s) {
    MOTION_RETURN_IF_ERROR(core::poll_interrupt(core::kPollEvery));
    const int first = s * seg;
    const int frames = std::min(seg, total_frames - first);
    const WaveletSegment ws = wavelet_segment(frames, levels);
    const std::vector<bool> roi = roi_coefficients(ws, local_roi(setup.roi_frames, first, frames));
    source.begin_segment(first, frames);
    std::vector<std::vector<std::int64_t>> q(setup.tracks.size());
    std::vector<std::vector<std::vector<double>>> recon(setup.tracks.size());
    for (std::size_t t = 0; t < setup.tracks.size(); ++t) {
      MOTION_RETURN_IF_ERROR(core::poll_interrupt(static_cast<std::uint64_t>(frames)));
      MOTION_ASSIGN_OR_RETURN(
          q[t], quantize_track(ws, setup.tracks[t], roi, setup.shift, source.signal(static_cast<int>(t))));
      recon[t] = reconstruct_track(ws, setup.tracks[t], roi, setup.shift, q[t], 0);
      source.decoded(static_cast<int>(t), recon[t][0]);
      for (std::int64_t v : q[t]) out.log.by_class[setup.tracks[t].klass].push_back(v);
    }
    for (int l = levels; l >= 0; --l) {
      std::vector<const std::vector<double>*> signals;
      for (const auto& r : recon) signals.push_back(&r[at(l)]);
      chunks[at(l)][at(s)] = encode_wavelet_chunk(ws, l, setup.tracks, q, signals, favour_speed);
      pad_for_reader(&chunks[at(l)][at(s)].bytes, frames, header.skeleton.channel_count());
    }
  }
  for (int l = levels; l >= 0; --l) {
    for (int s = 0; s < segments; ++s) {
      stream::ChunkEntry entry;
      entry.first_frame = static_cast<std::uint32_t>(s * seg);
      entry.frames = static_cast<std::uint32_t>(std::min(seg, total_frames - s * seg));
      entry.level = static_cast<std::uint8_t>(l);
      entry.coder = chunks[at(l)][at(s)].coder;
      header.chunks.push_back(entry);
      out.chunks.push_back(std::move(chunks[at(l)][at(s)].bytes));
    }
  }
  return Status();
}

}  // namespace motion::codecs
