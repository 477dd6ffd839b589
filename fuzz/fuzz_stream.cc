// libFuzzer target: the stream decoders of every codec on arbitrary bytes.
//
// Input: an 8-byte prefix, then the stream.
//   byte 0  which calls to make (bit set): 1 decode_stream, 2 decode_stream_range,
//           4 decode_stream_level (and the needed_chunks check), 8 preview_stream,
//           16 decode_trajectory, 32 stream_info_json
//   byte 1  bit 0: repair the header and chunk CRCs after mutation (fuzz_support.h)
//   2..3    from (u16 little-endian, taken modulo frames + 2, minus 1: -1 .. frames)
//   4..5    to   (likewise)
//   6       level (modulo 10); quality layer (byte / 10, modulo 4: beyond a
//           stream's last layer, full quality)
//   7       node  (modulo nodes + 1)
//
// Checks, beyond no crash / hang / leak / UB: a decode that succeeds returns
// what the header promises (frames, skeleton, values = frames x channels); the
// partial reads agree with the whole decode bit for bit (a range = those rows
// of the whole clip, level 0 = the range); a level decode reads only the
// chunks needed_chunks names (the others zeroed give the same clip); a preview
// is a stream the decoders read (when its source decodes).
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

#include "fuzz_support.h"
#include "motion/codec.h"
#include "motion/info_json.h"

namespace {

bool same_values(const motion::Clip& a, const motion::Clip& b) {
  return a.frames == b.frames && a.values.size() == b.values.size() &&
         (a.values.empty() || std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)) == 0);
}

// Rows [from, to] of `whole` equal `part`'s rows.
bool rows_match(const motion::Clip& whole, const motion::Clip& part, int from, int to) {
  const std::size_t c = static_cast<std::size_t>(whole.channel_count());
  if (part.frames != to - from + 1 || part.values.size() != static_cast<std::size_t>(part.frames) * c) return false;
  if (c == 0) return true;
  return std::memcmp(whole.frame(from), part.values.data(), part.values.size() * sizeof(double)) == 0;
}

void check_clip(const motion::StreamInfo& info, const motion::Clip& clip) {
  MOTION_FUZZ_CHECK(clip.skeleton.same_as(info.skeleton), "decoded skeleton differs from the header's");
  MOTION_FUZZ_CHECK(
      clip.values.size() == static_cast<std::size_t>(clip.frames) * static_cast<std::size_t>(clip.channel_count()),
      "values != frames x channels");
}

int pick(int raw, int frames) { return raw % (frames + 2) - 1; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 8) return 0;
  const unsigned ops = data[0];
  const bool repair = (data[1] & 1) != 0;
  const int raw_from = data[2] | (data[3] << 8);
  const int raw_to = data[4] | (data[5] << 8);
  const int level = data[6] % 10;
  const int layer = data[6] / 10 % 4;
  const int raw_node = data[7];
  std::vector<std::uint8_t> s(data + 8, data + size);
  if (repair) motion_fuzz::repair_checksums(&s);

  motion::StatusOr<motion::StreamInfo> info = motion::read_stream_info(s.data(), s.size());
  if (!info.ok()) {
    MOTION_FUZZ_CHECK(!motion::decode_stream(s.data(), s.size()).ok(), "decoded a stream whose header is refused");
    return 0;
  }
  const int frames = info->frames;
  MOTION_FUZZ_CHECK(frames >= 1, "a header with no frames");
  if (ops & 32) (void)motion::stream_info_json(*info);
  const int from = pick(raw_from, frames);
  const int to = pick(raw_to, frames);
  const bool range_ok = from >= 0 && from <= to && to < frames;

  std::optional<motion::Clip> whole;
  if (ops & 1) {
    motion::StatusOr<motion::Clip> d = motion::decode_stream(s.data(), s.size());
    if (d.ok()) {
      MOTION_FUZZ_CHECK(d->frames == frames, "decode_stream frames != header frames");
      check_clip(*info, *d);
      whole = std::move(d).value();
    }
  }
  std::optional<motion::Clip> range;
  if (ops & 2) {
    motion::StatusOr<motion::Clip> r = motion::decode_stream_range(s.data(), s.size(), from, to);
    MOTION_FUZZ_CHECK(range_ok || !r.ok(), "decode_stream_range accepted a range outside the clip");
    if (whole && range_ok) MOTION_FUZZ_CHECK(r.ok(), "the whole clip decodes but a range of it does not");
    if (r.ok()) {
      check_clip(*info, *r);
      if (whole) MOTION_FUZZ_CHECK(rows_match(*whole, *r, from, to), "a range differs from the whole decode");
      range = std::move(r).value();
    }
  }
  const bool full_quality = layer + 1 >= info->layers;  // a layer decode is the full one
  if (ops & 4) {
    motion::StatusOr<motion::Clip> l = motion::decode_stream_level(s.data(), s.size(), level, from, to, layer);
    if (l.ok()) {
      check_clip(*info, *l);
      if (level == 0 && full_quality && range)
        MOTION_FUZZ_CHECK(same_values(*l, *range), "level 0 differs from the range decode");
      // The chunks needed_chunks leaves out are not read: zero them and decode again.
      const std::vector<int> needed = motion::needed_chunks(*info, level, from, to, layer);
      std::vector<std::uint8_t> sparse(s.size(), 0);
      std::memcpy(sparse.data(), s.data(), std::min(info->header_bytes, s.size()));
      for (int k : needed) {
        MOTION_FUZZ_CHECK(k >= 0 && static_cast<std::size_t>(k) < info->chunks.size(), "needed_chunks out of range");
        const motion::ChunkInfo& c = info->chunks[static_cast<std::size_t>(k)];
        if (c.offset < s.size())
          std::memcpy(sparse.data() + c.offset, s.data() + c.offset, std::min(c.size, s.size() - c.offset));
      }
      motion::StatusOr<motion::Clip> l2 =
          motion::decode_stream_level(sparse.data(), sparse.size(), level, from, to, layer);
      MOTION_FUZZ_CHECK(l2.ok(), "a level decode needs a chunk needed_chunks left out");
      MOTION_FUZZ_CHECK(same_values(*l, *l2), "a level decode differs without the chunks needed_chunks left out");
    }
  }
  if (ops & 8) {
    motion::StatusOr<std::vector<std::uint8_t>> p = motion::preview_stream(s.data(), s.size(), level, layer);
    if (p.ok()) {
      motion::StatusOr<motion::StreamInfo> pi = motion::read_stream_info(p->data(), p->size());
      MOTION_FUZZ_CHECK(pi.ok(), pi.status().message().c_str());
      const int expect = (frames - 1) / (1 << level) + 1;
      MOTION_FUZZ_CHECK(pi->frames == expect, "a preview's frame count");
      // A level-0 preview is the stream itself and progressive previews copy chunks
      // undecoded, so both decode when the source does; the others are encoded afresh
      // and always decode.
      motion::StatusOr<motion::Clip> pd = motion::decode_stream(p->data(), p->size());
      if (level == 0 && full_quality) {
        MOTION_FUZZ_CHECK(p->size() <= s.size() && std::memcmp(p->data(), s.data(), p->size()) == 0,
                          "a level-0 preview is not the stream itself");
        if (whole) MOTION_FUZZ_CHECK(pd.ok(), pd.status().message().c_str());
      } else if (whole || info->levels == 0) {
        MOTION_FUZZ_CHECK(pd.ok(), pd.status().message().c_str());
      }
    }
  }
  if (ops & 16) {
    const int node = raw_node % (info->skeleton.node_count() + 1) - (raw_node & 128 ? 1 : 0);
    motion::StatusOr<std::vector<Eigen::Vector3d>> t = motion::decode_trajectory(s.data(), s.size(), node, from, to);
    if (t.ok()) {
      MOTION_FUZZ_CHECK(range_ok && node >= 0 && node < info->skeleton.node_count(),
                        "a trajectory of a bad node or range");
      MOTION_FUZZ_CHECK(t->size() == static_cast<std::size_t>(to - from + 1), "a trajectory of the wrong length");
    }
  }
  return 0;
}
