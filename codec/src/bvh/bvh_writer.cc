// BVH writer: tab indentation, shortest round-trip numbers (std::to_chars).
#include <charconv>
#include <cstdio>
#include <string>

#include "motion/bvh.h"

namespace motion {
namespace {

void append_double(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void append_indent(std::string& out, int depth) { out.append(static_cast<std::size_t>(depth), '\t'); }

void write_node(const Skeleton& sk, int index, int depth, std::string& out) {
  const Node& n = sk.nodes[static_cast<std::size_t>(index)];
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
  for (int c : n.children) write_node(sk, c, depth + 1, out);
  append_indent(out, depth);
  out += "}\n";
}

}  // namespace

std::string format_bvh(const Clip& clip) {
  std::string out;
  const std::size_t count = clip.values.size();
  out.reserve(4096 + count * 10);
  out += "HIERARCHY\n";
  for (int r : clip.skeleton.roots()) write_node(clip.skeleton, r, 0, out);
  out += "MOTION\nFrames: ";
  out += std::to_string(clip.frames);
  out += "\nFrame Time: ";
  append_double(out, clip.frame_time);
  out += '\n';
  const int channels = clip.channel_count();
  if (channels == 0) return out;
  char buf[32];
  for (int f = 0; f < clip.frames; ++f) {
    const double* row = clip.frame(f);
    for (int c = 0; c < channels; ++c) {
      auto r = std::to_chars(buf, buf + sizeof buf, row[c]);
      out.append(buf, r.ptr);
      out += c + 1 < channels ? ' ' : '\n';
    }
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
