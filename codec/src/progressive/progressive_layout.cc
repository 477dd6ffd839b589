#include "progressive/progressive_layout.h"

#include <algorithm>
#include <string>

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
    return bad("segment length " + std::to_string(g->segment_frames) + " is not a multiple of 2^" +
               std::to_string(levels));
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

std::size_t progressive_chunk(const stream::StreamHeader& h, int segment, int level) {
  return at(h.levels - level) * at(segment_count(h)) + at(segment);
}

Status check_progressive_index(const stream::StreamHeader& h) {
  const auto bad = [&](const std::string& what) {
    return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(h.header_size) + ": " + what);
  };
  if (h.segment_frames == 0 || h.segment_frames % (1u << h.levels) != 0) {
    return bad("segment length " + std::to_string(h.segment_frames) + " is not a multiple of 2^" +
               std::to_string(h.levels));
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
    if (c.offset > size)
      return Status(ErrorCode::kTruncated,
                    "stream offset " + std::to_string(size) + ": truncated before chunk " + std::to_string(i));
    MOTION_RETURN_IF_ERROR(stream::verify_chunk(h, i, data + c.offset, size - static_cast<std::size_t>(c.offset)));
    stream::ChunkEntry e;
    e.first_frame = static_cast<std::uint32_t>(c.first_frame / stride);
    e.frames = static_cast<std::uint32_t>((c.frames + stride - 1) / stride);
    e.level = static_cast<std::uint8_t>(c.level - level);
    e.coder = c.coder;
    p.chunks.push_back(e);
    chunks.emplace_back(data + c.offset, data + c.offset + c.size);
  }
  return stream::write_stream(p, chunks);
}

}  // namespace motion::codecs
