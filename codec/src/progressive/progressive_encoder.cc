#include "progressive/progressive_encoder.h"

#include <algorithm>

#include "core/work_budget.h"
#include "wavelet/band_encoder.h"

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

// The levels below this one are coded whole in the last layer (their earlier
// layers' values 0): a preview reads the coarse levels, and layering the fine
// ones cost bytes (docs/results.md, "Quality layers").
constexpr int kLayeredFromLevel = 3;

// Moves the coefficients of the bands of chunk levels below `from` into the last layer.
void fine_bands_in_last_layer(const WaveletSegment& ws, const std::vector<std::vector<std::int64_t>>& q, int from,
                              std::vector<std::vector<std::vector<std::int64_t>>>& d) {
  if (d.size() < 2) return;
  for (std::size_t b = 0; b < ws.band_size.size(); ++b) {
    if (ws.chunk_level(static_cast<int>(b)) >= from) continue;
    for (int k = 0; k < ws.band_size[b]; ++k) {
      const std::size_t i = at(ws.band_start[b] + k);
      for (std::size_t t = 0; t < q.size(); ++t) {
        for (auto& layer : d) layer[t][i] = 0;
        d.back()[t][i] = q[t][i];
      }
    }
  }
}

}  // namespace

Status encode_progressive(int total_frames, const ProgressiveSetup& setup, stream::StreamHeader& header,
                          ProgressiveSource& source, EncodedStream& out, bool favour_speed) {
  const int seg = static_cast<int>(header.segment_frames);
  const int levels = header.levels;
  const int segments = (total_frames + seg - 1) / seg;
  const std::vector<std::int64_t> ratios = layer_ratios(header);
  const int layers = static_cast<int>(ratios.size());
  // chunks[layer][level][segment]
  std::vector<std::vector<std::vector<CodedChunk>>> chunks(
      at(layers), std::vector<std::vector<CodedChunk>>(at(levels + 1), std::vector<CodedChunk>(at(segments))));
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
    }
    // Layer j's chunks: its values and the signals of layers 0..j (the last layer's are recon's).
    std::vector<std::vector<std::vector<std::int64_t>>> d = split_layers(q, ratios);
    fine_bands_in_last_layer(ws, q, kLayeredFromLevel, d);
    std::vector<std::vector<std::int64_t>> sum(q.size(), std::vector<std::int64_t>(at(frames), 0));
    std::vector<std::vector<std::int64_t>> earlier;
    for (int j = 0; j < layers; ++j) {
      for (std::size_t t = 0; t < q.size(); ++t) {
        for (std::int64_t v : d[at(j)][t]) out.log.by_class[setup.tracks[t].klass].push_back(v);
      }
      add_layer(sum, d[at(j)], ratios[at(j)]);
      std::vector<std::vector<std::vector<double>>> layer_recon;
      if (j + 1 < layers) {
        for (std::size_t t = 0; t < q.size(); ++t)
          layer_recon.push_back(reconstruct_track(ws, setup.tracks[t], roi, setup.shift, sum[t], 0));
      }
      const auto& signals_of = j + 1 < layers ? layer_recon : recon;
      for (int l = levels; l >= 0; --l) {
        std::vector<const std::vector<double>*> signals;
        for (const auto& r : signals_of) signals.push_back(&r[at(l)]);
        CodedChunk& c = chunks[at(j)][at(l)][at(s)];
        c = encode_wavelet_chunk(ws, l, setup.tracks, d[at(j)], signals, favour_speed, j > 0 ? &earlier : nullptr);
        pad_for_reader(&c.bytes, frames, header.skeleton.channel_count());
      }
      earlier = sum;
    }
  }
  for (int j = 0; j < layers; ++j) {
    for (int l = levels; l >= 0; --l) {
      for (int s = 0; s < segments; ++s) {
        stream::ChunkEntry entry;
        entry.first_frame = static_cast<std::uint32_t>(s * seg);
        entry.frames = static_cast<std::uint32_t>(std::min(seg, total_frames - s * seg));
        entry.level = static_cast<std::uint8_t>(l);
        entry.layer = static_cast<std::uint8_t>(j);
        entry.coder = chunks[at(j)][at(l)][at(s)].coder;
        header.chunks.push_back(entry);
        out.chunks.push_back(std::move(chunks[at(j)][at(l)][at(s)].bytes));
      }
    }
  }
  return Status();
}

}  // namespace motion::codecs
