// BVH writer: tab indentation, shortest round-trip numbers (std::to_chars).
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <string>
#include <vector>

#include "motion/bvh.h"

namespace motion {
namespace {

// The longest shortest-round-trip form of a double: "-2.2250738585072014e-308".
constexpr std::size_t kMaxDoubleChars = 24;

void append_double(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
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

}  // namespace

std::string format_bvh(const Clip& clip) {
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
  const std::size_t row_max = static_cast<std::size_t>(channels) * (kMaxDoubleChars + 1);
  for (int f = 0; f < frames; ++f) {
    const double* row = clip.values.data() + static_cast<std::size_t>(f) * static_cast<std::size_t>(channels);
    const std::size_t at = out.size();
    if (out.capacity() < at + row_max) out.reserve(std::max(out.capacity() * 2, at + row_max));
    out.resize(at + row_max);
    char* p = out.data() + at;
    char* const limit = out.data() + out.size();
    for (int c = 0; c < channels; ++c) {
      p = std::to_chars(p, limit, row[c]).ptr;
      *p++ = ' ';
    }
    p[-1] = '\n';
    out.resize(static_cast<std::size_t>(p - out.data()));
  }
  return out;
}

Status write_bvh_file(const Clip& clip, const std::string& path) {
  std::string text = format_bvh(clip);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return Status(ErrorCode::kIo, path + ": cannot open for writing");
  bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) return Status(ErrorCode::kIo, path + ": write error");
  return Status();
}

}  // namespace motion
