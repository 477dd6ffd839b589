// BVH writer: tab indentation, shortest round-trip numbers (std::to_chars),
// or fixed decimals per channel kind (motion/bvh_precision.h).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "motion/bvh.h"
#include "motion/bvh_precision.h"

namespace motion {
namespace {

// The longest shortest-round-trip form of a double: "-2.2250738585072014e-308".
constexpr std::size_t kMaxDoubleChars = 24;

void append_double(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// Fixed decimals are used below this magnitude; above it (or when no
// decimals are asked for) the value prints exactly, which is never longer.
constexpr double kFixedBelow = 1e15;
// The longest fixed form: sign, 15 digits, point, kMaxPrintDecimals decimals.
constexpr std::size_t kMaxFixedChars = 1 + 15 + 1 + kMaxPrintDecimals;

// `v` with `decimals` decimals (exactly when decimals < 0), trailing zeros
// and a bare point dropped, "-0" printed as "0".
char* print_value(char* p, char* limit, double v, int decimals) {
  if (decimals < 0 || !(std::fabs(v) < kFixedBelow)) return std::to_chars(p, limit, v).ptr;
  char* const start = p;
  char* end = std::to_chars(p, limit, v, std::chars_format::fixed, decimals).ptr;
  if (decimals > 0) {
    while (end[-1] == '0') --end;
    if (end[-1] == '.') --end;
  }
  if (end - start == 2 && start[0] == '-' && start[1] == '0') {
    start[0] = '0';
    end = start + 1;
  }
  return end;
}

void append_indent(std::string& out, int depth) { out.append(static_cast<std::size_t>(depth), '\t'); }

// The hierarchy, without recursion (a skeleton built in code can be deeper than
// the reader's max_depth): an explicit stack of nodes to open and to close.
void write_skeleton(const Skeleton& sk, std::string& out) {
  struct Item {
    int node;
    int depth;
    bool close;
  };
  std::vector<Item> stack;
  const std::vector<int> roots = sk.roots();
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, 0, false});
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    const Node& n = sk.nodes[static_cast<std::size_t>(item.node)];
    const int depth = item.depth;
    if (item.close) {
      append_indent(out, depth);
      out += "}\n";
      continue;
    }
    append_indent(out, depth);
    if (n.is_end_site) {
      out += "End Site\n";
    } else {
      out += n.parent < 0 ? "ROOT " : "JOINT ";
      out += n.name;
      out += '\n';
    }
    append_indent(out, depth);
    out += "{\n";
    append_indent(out, depth + 1);
    out += "OFFSET";
    for (int i = 0; i < 3; ++i) {
      out += ' ';
      append_double(out, n.offset[i]);
    }
    out += '\n';
    if (!n.is_end_site) {
      append_indent(out, depth + 1);
      out += "CHANNELS ";
      out += std::to_string(n.channels.size());
      for (Channel c : n.channels) {
        out += ' ';
        out += channel_name(c);
      }
      out += '\n';
    }
    stack.push_back({item.node, depth, true});
    for (auto it = n.children.rbegin(); it != n.children.rend(); ++it) stack.push_back({*it, depth + 1, false});
  }
}

// Each channel's decimals in a frame row.
std::vector<int> row_decimals(const Skeleton& sk, const BvhPrecision& precision) {
  std::vector<int> out(static_cast<std::size_t>(sk.channel_count()), kExactDecimals);
  for (const Node& n : sk.nodes) {
    for (std::size_t i = 0; i < n.channels.size(); ++i) {
      out[static_cast<std::size_t>(n.first_channel) + i] =
          is_position(n.channels[i]) ? precision.position_decimals : precision.rotation_decimals;
    }
  }
  return out;
}

}  // namespace

BvhPrecision fixed_precision(int decimals) {
  const int d = std::clamp(decimals, 0, kMaxPrintDecimals);
  return BvhPrecision{d, d};
}

std::string format_bvh(const Clip& clip) { return format_bvh(clip, BvhPrecision{}); }

std::string format_bvh(const Clip& clip, const BvhPrecision& precision) {
  const int channels = clip.channel_count();
  // Rows actually present: a Clip built in code with fewer values than
  // frames x channels is written with the complete rows it has, never read
  // past its end (and "Frames:" says how many were written).
  int frames = clip.frames < 0 ? 0 : clip.frames;
  if (channels > 0) {
    const std::size_t have = clip.values.size() / static_cast<std::size_t>(channels);
    if (have < static_cast<std::size_t>(frames)) frames = static_cast<int>(have);
  }
  std::string out;
  out.reserve(4096 + static_cast<std::size_t>(frames) * static_cast<std::size_t>(channels) * 10);
  out += "HIERARCHY\n";
  write_skeleton(clip.skeleton, out);
  out += "MOTION\nFrames: ";
  out += std::to_string(frames);
  out += "\nFrame Time: ";
  append_double(out, clip.frame_time);
  out += '\n';
  if (channels == 0) return out;
  // Each row goes straight into the string: grown by the longest a row can be
  // (a shortest double is at most 24 characters, plus its separator), written
  // with to_chars, then cut back to what was written.
  const std::vector<int> decimals = row_decimals(clip.skeleton, precision);
  const std::size_t row_max = static_cast<std::size_t>(channels) * (std::max(kMaxDoubleChars, kMaxFixedChars) + 1);
  for (int f = 0; f < frames; ++f) {
    const double* row = clip.values.data() + static_cast<std::size_t>(f) * static_cast<std::size_t>(channels);
    const std::size_t at = out.size();
    if (out.capacity() < at + row_max) out.reserve(std::max(out.capacity() * 2, at + row_max));
    out.resize(at + row_max);
    char* p = out.data() + at;
    char* const limit = out.data() + out.size();
    for (int c = 0; c < channels; ++c) {
      p = print_value(p, limit, row[c], decimals[static_cast<std::size_t>(c)]);
      *p++ = ' ';
    }
    p[-1] = '\n';
    out.resize(static_cast<std::size_t>(p - out.data()));
  }
  return out;
}

Status write_bvh_file(const Clip& clip, const std::string& path) { return write_bvh_file(clip, path, BvhPrecision{}); }

Status write_bvh_file(const Clip& clip, const std::string& path, const BvhPrecision& precision) {
  std::string text = format_bvh(clip, precision);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return Status(ErrorCode::kIo, path + ": cannot open for writing");
  bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) return Status(ErrorCode::kIo, path + ": write error");
  return Status();
}

}  // namespace motion
