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

std::size_t progressive_chunk(const stream::StreamHeader& h, int segment, int level, int layer) {
  const std::size_t segments = at(segment_count(h));
  return (at(layer) * (at(h.levels) + 1) + at(h.levels - level)) * segments + at(segment);
}

std::vector<std::int64_t> layer_ratios(const stream::StreamHeader& h) {
  if (h.layer_steps.empty()) return {1};
  return std::vector<std::int64_t>(h.layer_steps.begin(), h.layer_steps.end());
}

namespace {

// round(v / r), halves away from zero, in integers (r >= 1).
std::int64_t rounded_share(std::int64_t v, std::int64_t r) {
  const std::int64_t m = v < 0 ? -v : v;
  const std::int64_t d = (m + r / 2) / r;
  return v < 0 ? -d : d;
}

}  // namespace

std::vector<std::vector<std::vector<std::int64_t>>> split_layers(const std::vector<std::vector<std::int64_t>>& q,
                                                                 const std::vector<std::int64_t>& ratios) {
  std::vector<std::vector<std::vector<std::int64_t>>> out(ratios.size(), q);
  std::vector<std::vector<std::int64_t>> left = q;
  for (std::size_t j = 0; j < ratios.size(); ++j) {
    for (std::size_t t = 0; t < q.size(); ++t) {
      for (std::size_t i = 0; i < q[t].size(); ++i) {
        const std::int64_t d = rounded_share(left[t][i], ratios[j]);
        out[j][t][i] = d;
        left[t][i] -= d * ratios[j];
      }
    }
  }
  return out;
}

void add_layer(std::vector<std::vector<std::int64_t>>& sum, const std::vector<std::vector<std::int64_t>>& d,
               std::int64_t ratio) {
  for (std::size_t t = 0; t < sum.size(); ++t) {
    for (std::size_t i = 0; i < sum[t].size(); ++i) sum[t][i] += d[t][i] * ratio;
  }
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
  const int layers = h.layers;
  if (h.chunks.size() != at(segments) * at(h.levels + 1) * at(layers)) {
    return bad(std::to_string(h.chunks.size()) + " chunks, expected " + std::to_string(segments) + " segments x " +
               std::to_string(h.levels + 1) + " levels" +
               (layers > 1 ? " x " + std::to_string(layers) + " layers" : ""));
  }
  for (int q = 0; q < layers; ++q) {
    for (int l = h.levels; l >= 0; --l) {
      for (int s = 0; s < segments; ++s) {
        const std::size_t i = progressive_chunk(h, s, l, q);
        const stream::ChunkEntry& c = h.chunks[i];
        if (c.level != l || c.layer != q || c.first_frame != static_cast<std::uint64_t>(s) * h.segment_frames) {
          return bad("chunk " + std::to_string(i) + " is not level " + std::to_string(l) +
                     (layers > 1 ? ", layer " + std::to_string(q) : "") + " of segment " + std::to_string(s));
        }
      }
    }
  }
  return Status();
}

StatusOr<std::vector<std::uint8_t>> progressive_preview(const stream::StreamHeader& h, const std::uint8_t* data,
                                                        std::size_t size, int level, int layer) {
  stream::ByteReader r = stream::params_reader(h);
  Geometry g;
  MOTION_RETURN_IF_ERROR(read_geometry(h, r, &g));
  const std::uint64_t stride = std::uint64_t{1} << level;
  stream::StreamHeader p = h;
  p.frames = static_cast<std::uint32_t>((h.frames + stride - 1) / stride);
  p.frame_time = h.frame_time * static_cast<double>(stride);
  p.segment_frames = static_cast<std::uint32_t>(h.segment_frames / stride);
  p.levels = static_cast<std::uint8_t>(h.levels - level);
  const int layers = std::min(std::max(layer, 0), static_cast<int>(h.layers) - 1) + 1;
  if (!h.layer_steps.empty()) {
    p.layers = static_cast<std::uint8_t>(layers);
    p.layer_steps.assign(h.layer_steps.begin(), h.layer_steps.begin() + layers);
    p.layer_errors.clear();
    for (int l = level; l <= h.levels; ++l) {
      for (int q = 0; q < layers; ++q) {
        const std::size_t cell = stream::layer_cell(h, l, q) * 2;
        if (cell + 1 < h.layer_errors.size()) {
          p.layer_errors.push_back(h.layer_errors[cell]);
          p.layer_errors.push_back(h.layer_errors[cell + 1]);
        }
      }
    }
  }
  g.base += level;
  stream::ByteWriter w;
  write_geometry(w, g);
  w.bytes(std::vector<std::uint8_t>(h.params.begin() + static_cast<std::ptrdiff_t>(r.pos()), h.params.end()));
  p.params = w.take();
  p.chunks.clear();
  std::vector<std::vector<std::uint8_t>> chunks;
  for (std::size_t i = 0; i < h.chunks.size(); ++i) {
    const stream::ChunkEntry& c = h.chunks[i];
    if (c.level < level || c.layer >= layers) continue;
    if (c.offset > size)
      return Status(ErrorCode::kTruncated,
                    "stream offset " + std::to_string(size) + ": truncated before chunk " + std::to_string(i));
    MOTION_RETURN_IF_ERROR(stream::verify_chunk(h, i, data + c.offset, size - static_cast<std::size_t>(c.offset)));
    stream::ChunkEntry e;
    e.first_frame = static_cast<std::uint32_t>(c.first_frame / stride);
    e.frames = static_cast<std::uint32_t>((c.frames + stride - 1) / stride);
    e.level = static_cast<std::uint8_t>(c.level - level);
    e.coder = c.coder;
    e.layer = c.layer;
    p.chunks.push_back(e);
    chunks.emplace_back(data + c.offset, data + c.offset + c.size);
  }
  return stream::write_stream(p, chunks);
}

}  // namespace motion::codecs
