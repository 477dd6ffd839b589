#include "codecs/progressive.h"

#include <algorithm>

namespace motion::codecs {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

int segment_count(const stream::StreamHeader& h) {
  const std::uint64_t seg = std::max<std::uint32_t>(h.segment_frames, 1);
  return static_cast<int>((std::uint64_t{h.frames} + seg - 1) / seg);
}

}  // namespace

void write_geometry(stream::ByteWriter& w, const Geometry& g) {
  w.varint(static_cast<std::uint64_t>(g.base));
  w.varint(g.frames);
  w.varint(g.segment_frames);
}

Status read_geometry(const stream::StreamHeader& h, stream::ByteReader& r, Geometry* g) {
  g->base = static_cast<int>(r.count(16, "preview level"));
  g->frames = static_cast<std::uint32_t>(r.count(stream::kMaxFrames, "original frame count"));
  g->segment_frames = static_cast<std::uint32_t>(r.count(stream::kMaxFrames, "original segment length"));
  if (!r.ok()) return r.status();
  const std::uint64_t stride = std::uint64_t{1} << g->base;
  const int levels = h.levels + g->base;
  const auto bad = [&](const std::string& what) {
    return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(h.params_offset) + ": " + what);
  };
  if (levels > 30 || g->segment_frames == 0 || g->segment_frames % (std::uint64_t{1} << levels) != 0) {
    return bad("segment length " + std::to_string(g->segment_frames) + " is not a multiple of 2^" + std::to_string(levels));
  }
  if ((g->frames + stride - 1) / stride != h.frames || g->segment_frames / stride != h.segment_frames) {
    return bad("the original frames and segment length do not match the header");
  }
  return Status();
}

std::vector<std::pair<int, int>> local_roi(const std::vector<std::pair<int, int>>& frames, int first, int count) {
  std::vector<std::pair<int, int>> out;
  for (const auto& [a, b] : frames) {
    const int lo = std::max(a, first);
    const int hi = std::min(b, first + count - 1);
    if (lo <= hi) out.emplace_back(lo - first, hi - first);
  }
  return out;
}

Status encode_progressive(int total_frames, const ProgressiveSetup& setup, stream::StreamHeader& header,
                          ProgressiveSource& source, EncodedStream& out) {
  const int seg = static_cast<int>(header.segment_frames);
  const int levels = header.levels;
  const int segments = (total_frames + seg - 1) / seg;
  // chunks[level][segment]
  std::vector<std::vector<std::vector<std::uint8_t>>> chunks(at(levels + 1), std::vector<std::vector<std::uint8_t>>(at(segments)));
  for (int s = 0; s < segments; ++s) {
    const int first = s * seg;
    const int frames = std::min(seg, total_frames - first);
    const WaveletSegment ws = wavelet_segment(frames, levels);
    const std::vector<bool> roi = roi_coefficients(ws, local_roi(setup.roi_frames, first, frames));
    source.begin_segment(first, frames);
    std::vector<std::vector<std::int64_t>> q(setup.tracks.size());
    std::vector<std::vector<std::vector<double>>> recon(setup.tracks.size());
    for (std::size_t t = 0; t < setup.tracks.size(); ++t) {
      MOTION_ASSIGN_OR_RETURN(q[t], quantize_track(ws, setup.tracks[t], roi, setup.shift, source.signal(static_cast<int>(t))));
      recon[t] = reconstruct_track(ws, setup.tracks[t], roi, setup.shift, q[t], 0);
      source.decoded(static_cast<int>(t), recon[t][0]);
      for (std::int64_t v : q[t]) out.log.by_class[setup.tracks[t].klass].push_back(v);
    }
    for (int l = levels; l >= 0; --l) {
      std::vector<const std::vector<double>*> signals;
      for (const auto& r : recon) signals.push_back(&r[at(l)]);
      chunks[at(l)][at(s)] = encode_wavelet_chunk(ws, l, setup.tracks, q, signals);
    }
  }
  for (int l = levels; l >= 0; --l) {
    for (int s = 0; s < segments; ++s) {
      stream::ChunkEntry entry;
      entry.first_frame = static_cast<std::uint32_t>(s * seg);
      entry.frames = static_cast<std::uint32_t>(std::min(seg, total_frames - s * seg));
      entry.level = static_cast<std::uint8_t>(l);
      header.chunks.push_back(entry);
      out.chunks.push_back(std::move(chunks[at(l)][at(s)]));
    }
  }
  return Status();
}

std::size_t progressive_chunk(const stream::StreamHeader& h, int segment, int level) {
  return at(h.levels - level) * at(segment_count(h)) + at(segment);
}

Status check_progressive_index(const stream::StreamHeader& h) {
  const auto bad = [&](const std::string& what) {
    return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(h.header_size) + ": " + what);
  };
  if (h.segment_frames == 0 || h.segment_frames % (1u << h.levels) != 0) {
    return bad("segment length " + std::to_string(h.segment_frames) + " is not a multiple of 2^" + std::to_string(h.levels));
  }
  const int segments = segment_count(h);
  if (h.chunks.size() != at(segments) * at(h.levels + 1)) {
    return bad(std::to_string(h.chunks.size()) + " chunks, expected " + std::to_string(segments) + " segments x " +
               std::to_string(h.levels + 1) + " levels");
  }
  for (int l = h.levels; l >= 0; --l) {
    for (int s = 0; s < segments; ++s) {
      const stream::ChunkEntry& c = h.chunks[progressive_chunk(h, s, l)];
      if (c.level != l || c.first_frame != static_cast<std::uint64_t>(s) * h.segment_frames) {
        return bad("chunk " + std::to_string(progressive_chunk(h, s, l)) + " is not level " + std::to_string(l) +
                   " of segment " + std::to_string(s));
      }
    }
  }
  return Status();
}

StatusOr<std::vector<std::vector<double>>> decode_progressive_segment(
    const stream::StreamHeader& h, const ProgressiveSetup& setup, int segment, int level,
    const std::function<StatusOr<std::pair<const std::uint8_t*, std::size_t>>(int level)>& chunk) {
  // In the original clip's frames and levels (Geometry).
  const Geometry& g = setup.geometry;
  const int base = g.base;
  const int first = segment * static_cast<int>(g.segment_frames);
  const int frames = std::min(static_cast<int>(g.segment_frames), static_cast<int>(g.frames) - first);
  const WaveletSegment ws = wavelet_segment(frames, h.levels + base);
  const std::vector<bool> roi = roi_coefficients(ws, local_roi(setup.roi_frames, first, frames));
  std::vector<std::vector<std::int64_t>> q(setup.tracks.size(), std::vector<std::int64_t>(at(frames), 0));
  std::vector<std::uint32_t> crcs;
  for (int l = h.levels; l >= level; --l) {
    MOTION_ASSIGN_OR_RETURN(const auto bytes, chunk(l));
    const auto [data, size] = bytes;
    const stream::ChunkEntry& c = h.chunks[progressive_chunk(h, segment, l)];
    MOTION_ASSIGN_OR_RETURN(std::uint32_t crc, decode_wavelet_chunk(ws, l + base, setup.tracks, data, size, c.offset, &q));
    crcs.push_back(crc);
  }
  std::vector<std::vector<std::vector<double>>> recon(setup.tracks.size());
  for (std::size_t t = 0; t < setup.tracks.size(); ++t) {
    recon[t] = reconstruct_track(ws, setup.tracks[t], roi, setup.shift, q[t], level + base);
  }
  for (int l = h.levels; l >= level; --l) {
    std::vector<const std::vector<double>*> signals;
    for (const auto& r : recon) signals.push_back(&r[at(l - level)]);
    if (signals_checksum(signals) != crcs[at(h.levels - l)]) {
      const stream::ChunkEntry& c = h.chunks[progressive_chunk(h, segment, l)];
      return Status(ErrorCode::kChecksum, "stream offset " + std::to_string(c.offset) + ": the decoded values of level " +
                                              std::to_string(l) + " of segment " + std::to_string(segment) +
                                              " do not match their checksum");
    }
  }
  std::vector<std::vector<double>> out;
  for (auto& r : recon) out.push_back(std::move(r[0]));
  return out;
}

StatusOr<std::vector<std::uint8_t>> progressive_preview(const stream::StreamHeader& h, const std::uint8_t* data,
                                                        std::size_t size, int level) {
  stream::ByteReader r = stream::params_reader(h);
  Geometry g;
  MOTION_RETURN_IF_ERROR(read_geometry(h, r, &g));
  const std::uint64_t stride = std::uint64_t{1} << level;
  stream::StreamHeader p = h;
  p.frames = static_cast<std::uint32_t>((h.frames + stride - 1) / stride);
  p.frame_time = h.frame_time * static_cast<double>(stride);
  p.segment_frames = static_cast<std::uint32_t>(h.segment_frames / stride);
  p.levels = static_cast<std::uint8_t>(h.levels - level);
  g.base += level;
  stream::ByteWriter w;
  write_geometry(w, g);
  w.bytes(std::vector<std::uint8_t>(h.params.begin() + static_cast<std::ptrdiff_t>(r.pos()), h.params.end()));
  p.params = w.take();
  p.chunks.clear();
  std::vector<std::vector<std::uint8_t>> chunks;
  for (std::size_t i = 0; i < h.chunks.size(); ++i) {
    const stream::ChunkEntry& c = h.chunks[i];
    if (c.level < level) continue;
    if (c.offset > size) return Status(ErrorCode::kTruncated, "stream offset " + std::to_string(size) + ": truncated before chunk " + std::to_string(i));
    MOTION_RETURN_IF_ERROR(stream::verify_chunk(h, i, data + c.offset, size - static_cast<std::size_t>(c.offset)));
    stream::ChunkEntry e;
    e.first_frame = static_cast<std::uint32_t>(c.first_frame / stride);
    e.frames = static_cast<std::uint32_t>((c.frames + stride - 1) / stride);
    e.level = static_cast<std::uint8_t>(c.level - level);
    p.chunks.push_back(e);
    chunks.emplace_back(data + c.offset, data + c.offset + c.size);
  }
  return stream::write_stream(p, chunks);
}

}  // namespace motion::codecs
