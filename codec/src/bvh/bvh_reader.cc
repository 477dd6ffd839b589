// BVH parser: HIERARCHY (iterative, depth-limited) then MOTION (line-based rows).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unordered_set>

#include "bvh_lexer.h"
#include "core/work_budget.h"
#include "motion/bvh.h"

namespace motion {
namespace {

using bvh_internal::Lexer;

// The longest joint name accepted (streams store names up to this length).
constexpr std::size_t kMaxNameLength = 4096;

bool parse_channel(std::string_view w, Channel* out) {
  static constexpr std::string_view kNames[] = {"Xposition", "Yposition", "Zposition",
                                                "Xrotation", "Yrotation", "Zrotation"};
  for (int i = 0; i < 6; ++i) {
    if (w == kNames[i]) {
      *out = static_cast<Channel>(i);
      return true;
    }
  }
  return false;
}

std::string quoted(std::string_view w, const Lexer& lx, std::size_t at) {
  if (w.empty()) return "the end of the file";
  return "'" + lx.word_at(at) + "'";
}

class HierarchyParser {
 public:
  HierarchyParser(Lexer& lx, Skeleton& sk, const BvhReadOptions& opt) : lx_(lx), sk_(sk), opt_(opt) {}

  Status parse() {
    std::string_view t = lx_.next_token();
    if (t != "HIERARCHY") return expected("'HIERARCHY' at the start of the file", t);
    t = lx_.next_token();
    if (t != "ROOT") return expected("'ROOT'", t);
    while (t == "ROOT") {
      MOTION_RETURN_IF_ERROR(parse_root());
      t = lx_.peek_token();
      if (t == "ROOT") lx_.next_token();
    }
    return Status();
  }

 private:
  Status expected(const std::string& what, std::string_view found) {
    ErrorCode code = found.empty() ? ErrorCode::kUnexpectedEnd : ErrorCode::kSyntax;
    return lx_.error_at(lx_.token_start(), code,
                        "expected " + what + ", found " + quoted(found, lx_, lx_.token_start()));
  }

  Status read_name(std::string* name) {
    std::string_view n = lx_.rest_of_line();
    std::size_t start = lx_.token_start();
    // A '{' on the same line as the name belongs to the block.
    if (!n.empty() && n.back() == '{') {
      n.remove_suffix(1);
      while (!n.empty() && (n.back() == ' ' || n.back() == '\t')) n.remove_suffix(1);
      lx_.rewind_to(start + n.size());
    }
    if (n.empty()) return lx_.error_at(start, ErrorCode::kSyntax, "expected a joint name");
    // Written back, a name ending in '{' would read as a shorter name and the block's brace.
    if (n.back() == '{') {
      return lx_.error_at(start + n.size() - 1, ErrorCode::kSyntax, "a joint name may not end with '{'");
    }
    if (n.size() > kMaxNameLength) {
      return lx_.error_at(start, ErrorCode::kLimit,
                          "a joint name longer than " + std::to_string(kMaxNameLength) + " characters");
    }
    for (std::size_t i = 0; i < n.size(); ++i) {
      unsigned char u = static_cast<unsigned char>(n[i]);
      if ((u < 0x20 && u != '\t') || u == 0x7f) {
        return lx_.error_at(start + i, ErrorCode::kSyntax,
                            u == '\r'
                                ? std::string("carriage return inside a joint name (a file with CR-only line ends?)")
                                : "control character in a joint name");
      }
    }
    *name = std::string(n);
    if (!names_.insert(*name).second) {
      bool site = end_site_names_.count(*name) != 0;
      return lx_.error_at(start, ErrorCode::kDuplicateName,
                          site ? "joint name '" + *name + "' is already the name of an End Site (<joint>_end)"
                               : "duplicate joint name '" + *name + "'");
    }
    return Status();
  }

  Status read_offset(Node* node) {
    std::string_view t = lx_.next_token();
    if (t != "OFFSET") return expected("'OFFSET'", t);
    for (int i = 0; i < 3; ++i) {
      lx_.skip_blank();
      if (lx_.at_line_end()) {
        return lx_.error_here(lx_.at_end() ? ErrorCode::kUnexpectedEnd : ErrorCode::kSyntax,
                              "expected 3 numbers after OFFSET, found " + std::to_string(i));
      }
      MOTION_RETURN_IF_ERROR(lx_.number(&node->offset[i]));
    }
    lx_.skip_blank();
    if (!lx_.at_line_end()) {
      return lx_.error_here(ErrorCode::kSyntax, "expected the end of the line after the 3 OFFSET numbers, found '" +
                                                    lx_.word_at(lx_.pos()) + "'");
    }
    return Status();
  }

  Status read_channels(Node* node) {
    std::string_view t = lx_.next_token();
    if (t != "CHANNELS") return expected("'CHANNELS'", t);
    lx_.skip_blank();
    std::size_t at = lx_.pos();
    double count_d = 0;
    if (lx_.at_line_end()) {
      return lx_.error_here(lx_.at_end() ? ErrorCode::kUnexpectedEnd : ErrorCode::kBadChannel,
                            "expected a channel count after CHANNELS");
    }
    MOTION_RETURN_IF_ERROR(lx_.number(&count_d));
    // Range first: casting an out-of-range double to int is undefined.
    if (!(count_d >= 0 && count_d <= 6) || count_d != static_cast<int>(count_d)) {
      return lx_.error_at(at, ErrorCode::kBadChannel,
                          "channel count must be an integer from 0 to 6, found '" + lx_.word_at(at) + "'");
    }
    int count = static_cast<int>(count_d);
    bool seen_pos[3] = {false, false, false};
    for (int i = 0; i < count; ++i) {
      lx_.skip_blank();
      if (lx_.at_line_end()) {
        return lx_.error_here(
            lx_.at_end() ? ErrorCode::kUnexpectedEnd : ErrorCode::kBadChannel,
            "CHANNELS says " + std::to_string(count) + " but lists " + std::to_string(i) + " channel names");
      }
      std::string_view w = lx_.next_token();
      Channel c;
      if (!parse_channel(w, &c)) {
        return lx_.error_at(lx_.token_start(), ErrorCode::kBadChannel,
                            "unknown channel '" + lx_.word_at(lx_.token_start()) +
                                "' (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)");
      }
      if (is_position(c)) {
        if (seen_pos[channel_axis(c)]) {
          return lx_.error_at(lx_.token_start(), ErrorCode::kBadChannel,
                              "channel '" + std::string(w) + "' listed twice");
        }
        seen_pos[channel_axis(c)] = true;
      }
      node->channels.push_back(c);
    }
    lx_.skip_blank();
    if (!lx_.at_line_end()) {
      return lx_.error_here(
          ErrorCode::kBadChannel,
          "CHANNELS says " + std::to_string(count) + " but lists more channel names: '" + lx_.word_at(lx_.pos()) + "'");
    }
    return Status();
  }

  // `at` is where the node's ROOT, JOINT or End keyword starts.
  Status add_node(Node node, int* index, const Lexer::Mark& at) {
    if (sk_.node_count() >= opt_.max_nodes) {
      return lx_.error_at(at, ErrorCode::kLimit,
                          "more than " + std::to_string(opt_.max_nodes) + " joints and End Sites");
    }
    *index = sk_.node_count();
    sk_.nodes.push_back(std::move(node));
    return Status();
  }

  // ROOT name { OFFSET CHANNELS (JOINT|End Site)* } without recursion.
  Status parse_root() {
    const Lexer::Mark root_at = lx_.mark_token();  // the ROOT keyword, just read
    Node root;
    MOTION_RETURN_IF_ERROR(read_name(&root.name));
    std::string_view t = lx_.next_token();
    if (t != "{") return expected("'{' after ROOT " + root.name, t);
    MOTION_RETURN_IF_ERROR(read_offset(&root));
    MOTION_RETURN_IF_ERROR(read_channels(&root));
    int index = 0;
    MOTION_RETURN_IF_ERROR(add_node(std::move(root), &index, root_at));
    std::vector<int> stack{index};  // open joint blocks
    std::vector<bool> has_end_site;
    has_end_site.push_back(false);
    while (!stack.empty()) {
      t = lx_.next_token();
      if (t == "}") {
        stack.pop_back();
        has_end_site.pop_back();
      } else if (t == "JOINT") {
        const Lexer::Mark joint_at = lx_.mark_token();
        if (static_cast<int>(stack.size()) >= opt_.max_depth) {
          return lx_.error_at(lx_.token_start(), ErrorCode::kTooDeep,
                              "joints nested more than " + std::to_string(opt_.max_depth) + " deep");
        }
        Node j;
        j.parent = stack.back();
        MOTION_RETURN_IF_ERROR(read_name(&j.name));
        t = lx_.next_token();
        if (t != "{") return expected("'{' after JOINT " + j.name, t);
        MOTION_RETURN_IF_ERROR(read_offset(&j));
        MOTION_RETURN_IF_ERROR(read_channels(&j));
        MOTION_RETURN_IF_ERROR(add_node(std::move(j), &index, joint_at));
        stack.push_back(index);
        has_end_site.push_back(false);
      } else if (t == "End") {
        const Lexer::Mark at = lx_.mark_token();
        t = lx_.next_token();
        if (t != "Site") return expected("'Site' after 'End'", t);
        if (has_end_site.back()) {
          return lx_.error_at(
              at, ErrorCode::kSyntax,
              "joint '" + sk_.nodes[static_cast<std::size_t>(stack.back())].name + "' has a second End Site");
        }
        has_end_site.back() = true;
        Node e;
        e.parent = stack.back();
        e.is_end_site = true;
        e.name = sk_.nodes[static_cast<std::size_t>(stack.back())].name + "_end";
        if (names_.count(e.name) != 0) {
          return lx_.error_at(at, ErrorCode::kDuplicateName,
                              "the End Site of '" + sk_.nodes[static_cast<std::size_t>(stack.back())].name +
                                  "' would be named '" + e.name + "', which a joint already has");
        }
        names_.insert(e.name);
        end_site_names_.insert(e.name);
        t = lx_.next_token();
        if (t != "{") return expected("'{' after End Site", t);
        MOTION_RETURN_IF_ERROR(read_offset(&e));
        t = lx_.next_token();
        if (t != "}") {
          if (t == "JOINT" || t == "End" || t == "CHANNELS") {
            return lx_.error_at(lx_.token_start(), ErrorCode::kSyntax,
                                "an End Site has only an OFFSET; found '" + std::string(t) + "' inside it");
          }
          return expected("'}' closing the End Site", t);
        }
        MOTION_RETURN_IF_ERROR(add_node(std::move(e), &index, at));
      } else if (t.empty()) {
        return lx_.error_here(ErrorCode::kUnexpectedEnd, "the file ends inside joint '" +
                                                             sk_.nodes[static_cast<std::size_t>(stack.back())].name +
                                                             "': expected 'JOINT', 'End Site' or '}'");
      } else if (t == "MOTION") {
        return lx_.error_at(lx_.token_start(), ErrorCode::kSyntax,
                            "'MOTION' before joint '" + sk_.nodes[static_cast<std::size_t>(stack.back())].name +
                                "' is closed: missing '}'");
      } else {
        return expected("'JOINT', 'End Site' or '}'", t);
      }
    }
    return Status();
  }

  Lexer& lx_;
  Skeleton& sk_;
  const BvhReadOptions& opt_;
  std::unordered_set<std::string> names_;           // joints and End Sites
  std::unordered_set<std::string> end_site_names_;  // End Sites only, for messages
};

// "Frames:" / "Frames :" ; "Frame Time:" / "Frame Time :".
Status expect_label(Lexer& lx, std::string_view first, std::string_view second) {
  std::string label = std::string(first) + (second.empty() ? "" : " " + std::string(second)) + ":";
  std::string_view t = lx.next_token();
  std::size_t at = lx.token_start();
  auto fail = [&](std::string_view found) {
    ErrorCode code = found.empty() ? ErrorCode::kUnexpectedEnd : ErrorCode::kSyntax;
    return lx.error_at(at, code, "expected '" + label + "', found " + quoted(found, lx, at));
  };
  if (!second.empty()) {
    if (t != first) return fail(t);
    t = lx.next_token();
    at = lx.token_start();
    first = second;
  }
  if (t.size() == first.size() + 1 && t.substr(0, first.size()) == first && t.back() == ':') return Status();
  if (t == first) {
    t = lx.next_token();
    at = lx.token_start();
    if (t == ":") return Status();
  }
  return fail(t);
}

Status parse_motion(Lexer& lx, std::size_t text_size, Clip& clip) {
  std::string_view t = lx.next_token();
  if (t != "MOTION") {
    ErrorCode code = t.empty() ? ErrorCode::kUnexpectedEnd : ErrorCode::kSyntax;
    return lx.error_at(lx.token_start(), code,
                       "expected 'MOTION' after the hierarchy, found " + quoted(t, lx, lx.token_start()));
  }
  MOTION_RETURN_IF_ERROR(expect_label(lx, "Frames", ""));
  lx.skip_blank();
  std::size_t at = lx.pos();
  int frames_line = lx.line();
  double frames_d = 0;
  MOTION_RETURN_IF_ERROR(lx.number(&frames_d));
  // Every test before the cast: casting an out-of-range double is undefined.
  if (frames_d < 0 || frames_d != std::floor(frames_d)) {
    return lx.error_at(at, ErrorCode::kFrameCount, "Frames must be a whole number, found '" + lx.word_at(at) + "'");
  }
  if (frames_d < 1) return lx.error_at(at, ErrorCode::kFrameCount, "Frames is 0: a clip needs at least one frame");
  if (frames_d > 2147483647.0) {
    return lx.error_at(at, ErrorCode::kLimit, "Frames " + lx.word_at(at) + " is more than 2147483647");
  }
  const long long claimed = static_cast<long long>(frames_d);
  MOTION_RETURN_IF_ERROR(expect_label(lx, "Frame", "Time"));
  lx.skip_blank();
  at = lx.pos();
  MOTION_RETURN_IF_ERROR(lx.number(&clip.frame_time));
  if (!(clip.frame_time > 0)) {
    return lx.error_at(at, ErrorCode::kFrameTime, "Frame Time must be positive, found '" + lx.word_at(at) + "'");
  }
  lx.skip_blank();
  if (!lx.at_line_end()) {
    return lx.error_here(ErrorCode::kSyntax,
                         "expected the end of the line after Frame Time, found '" + lx.word_at(lx.pos()) + "'");
  }
  lx.consume_newline();

  const int channels = clip.skeleton.channel_count();
  // Reserve what the claim needs, but never more than the remaining text could
  // hold (each value takes at least 2 bytes): a claim alone sizes no allocation.
  const std::size_t remaining = text_size - lx.pos();
  clip.values.reserve(std::min(static_cast<std::size_t>(claimed) * static_cast<std::size_t>(channels), remaining / 2));
  long long rows = 0;
  std::vector<double>& v = clip.values;
  while (true) {
    lx.skip_blank();
    if (lx.at_end()) break;
    if (lx.at_line_end()) {  // blank line
      lx.consume_newline();
      continue;
    }
    if (rows == claimed) {
      return lx.error_here(ErrorCode::kFrameCount, "more motion rows than 'Frames: " + std::to_string(claimed) +
                                                       "' (line " + std::to_string(frames_line) + ") says");
    }
    if (channels == 0) {
      return lx.error_here(ErrorCode::kRowLength, "the skeleton has no channels but a motion row has values");
    }
    MOTION_RETURN_IF_ERROR(core::poll_interrupt(static_cast<std::uint64_t>(channels)));
    for (int c = 0; c < channels; ++c) {
      lx.skip_blank();
      if (lx.at_line_end()) {
        return lx.error_here(ErrorCode::kRowLength, "frame " + std::to_string(rows) + " has " + std::to_string(c) +
                                                        " values; the hierarchy has " + std::to_string(channels) +
                                                        " channels");
      }
      double x;
      MOTION_RETURN_IF_ERROR(lx.number(&x));
      v.push_back(x);
    }
    lx.skip_blank();
    if (!lx.at_line_end()) {
      return lx.error_here(ErrorCode::kRowLength,
                           "frame " + std::to_string(rows) + " has more than " + std::to_string(channels) + " values");
    }
    lx.consume_newline();
    ++rows;
  }
  if (rows < claimed && !(channels == 0 && rows == 0)) {
    return lx.error_here(ErrorCode::kFrameCount, "the file ends after " + std::to_string(rows) +
                                                     " motion rows; 'Frames: " + std::to_string(claimed) + "' (line " +
                                                     std::to_string(frames_line) + ") says more");
  }
  clip.frames = static_cast<int>(claimed);
  if (channels == 0) clip.values.clear();
  return Status();
}

}  // namespace

StatusOr<Clip> parse_bvh(std::string_view text, const std::string& source_name, const BvhReadOptions& options) {
  Clip clip;
  Lexer lx(text, source_name);
  {
    HierarchyParser hp(lx, clip.skeleton, options);
    MOTION_RETURN_IF_ERROR(hp.parse());
  }
  clip.skeleton.finalize();
  MOTION_RETURN_IF_ERROR(parse_motion(lx, text.size(), clip));
  clip.values.shrink_to_fit();
  clip.position_rule = options.position_rule ? *options.position_rule : detect_position_rule(clip);
  return clip;
}

StatusOr<std::string> read_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Status(ErrorCode::kIo, path + ": cannot open for reading");
  std::string data;
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) data.append(buf, n);
  bool err = std::ferror(f) != 0;
  std::fclose(f);
  if (err) return Status(ErrorCode::kIo, path + ": read error");
  return data;
}

StatusOr<Clip> read_bvh_file(const std::string& path, const BvhReadOptions& options) {
  MOTION_ASSIGN_OR_RETURN(std::string text, read_file(path));
  return parse_bvh(text, path, options);
}

}  // namespace motion
