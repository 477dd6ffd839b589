// The BVH reader on malformed input: every refusal names the exact error code
// and the line and column where the problem is ("<name>:LINE:COL: what"); no
// input crashes, hangs or sizes an allocation from a count it has not backed
// with text. The second half pins the dialects that must parse.
//
// Every input is built here; nothing comes from the corpus.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "motion/bvh.h"

// Global operator new, replaced to count the requests, their bytes and the
// largest single one: a parse of a few hundred bytes that claims 10^12 or
// 2^31-1 frames must not ask for more than a few kilobytes at once, and a
// parse refused at a limit must not do work proportional to what follows it.
// These counts bound the work where a wall-clock threshold would not (timing
// is for bench/bvh_bench.cc).
namespace {
std::atomic<std::size_t> g_largest_allocation{0};
std::atomic<std::size_t> g_allocations{0};
std::atomic<std::size_t> g_allocated_bytes{0};
void note_allocation(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  g_allocated_bytes.fetch_add(n, std::memory_order_relaxed);
  std::size_t seen = g_largest_allocation.load(std::memory_order_relaxed);
  while (n > seen && !g_largest_allocation.compare_exchange_weak(seen, n, std::memory_order_relaxed)) {
  }
}
void* allocate(std::size_t n) {
  note_allocation(n);
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

using motion::Clip;
using motion::ErrorCode;
using motion::parse_bvh;

constexpr const char* kName = "t.bvh";

// A small valid file. Line numbers (1-based) that the cases below rely on:
//   1 HIERARCHY        5 CHANNELS 6 ...      9 CHANNELS 3 ...    13 }  (End Site)
//   2 ROOT Hips        6 JOINT Spine        10 End Site          14 }  (Spine)
//   3 {                7 {                  11 {                 15 }  (Hips)
//   4 OFFSET 0 0 0     8 OFFSET 0 10 0      12 OFFSET 0 5 0      16 MOTION
//  17 Frames: 2       18 Frame Time: 0.033333   19, 20: rows of 9 values
const std::string kBase =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT Spine\n"
    "  {\n"
    "    OFFSET 0 10 0\n"
    "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 5 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.033333\n"
    "0 90 0 1 2 3 4 5 6\n"
    "0.5 90 0 1 2 3 4 5 6\n";

// kBase with the first occurrence of `from` replaced by `to` (which must exist).
std::string with(const std::string& text, std::string_view from, std::string_view to) {
  std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the text";
  if (at == std::string::npos) return text;
  std::string out = text;
  out.replace(at, from.size(), to);
  return out;
}
std::string with(std::string_view from, std::string_view to) { return with(kBase, from, to); }

// The hierarchy of kBase followed by a MOTION section.
std::string with_motion(std::string_view motion) {
  return kBase.substr(0, kBase.find("MOTION\n")) + std::string(motion);
}

// Lines of a text ("\n" separated; the last line may be empty).
std::vector<std::string_view> lines_of(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (true) {
    std::size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) {
      lines.push_back(text.substr(start));
      return lines;
    }
    lines.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
}

// Parses "<kName>:LINE:COL: " at the start of a message.
bool location_of(const std::string& message, int* line, int* col) {
  std::string prefix = std::string(kName) + ":";
  if (message.compare(0, prefix.size(), prefix) != 0) return false;
  const char* p = message.c_str() + prefix.size();
  char* end = nullptr;
  long l = std::strtol(p, &end, 10);
  if (end == p || *end != ':') return false;
  p = end + 1;
  long c = std::strtol(p, &end, 10);
  if (end == p || end[0] != ':' || end[1] != ' ' || end[2] == '\0') return false;
  *line = static_cast<int>(l);
  *col = static_cast<int>(c);
  return true;
}

// The codes parse_bvh may return.
bool is_parser_code(ErrorCode c) {
  switch (c) {
    case ErrorCode::kSyntax:
    case ErrorCode::kUnexpectedEnd:
    case ErrorCode::kBadNumber:
    case ErrorCode::kBadChannel:
    case ErrorCode::kDuplicateName:
    case ErrorCode::kTooDeep:
    case ErrorCode::kFrameCount:
    case ErrorCode::kFrameTime:
    case ErrorCode::kRowLength:
    case ErrorCode::kLimit: return true;
    default: return false;
  }
}

// A failure must be a parser code with a location inside the text: line 1..n,
// column 1..(length of that line + 1).
::testing::AssertionResult well_formed_failure(std::string_view text, const motion::Status& st) {
  if (st.ok()) return ::testing::AssertionFailure() << "parsed";
  if (!is_parser_code(st.code())) return ::testing::AssertionFailure() << "code " << static_cast<int>(st.code());
  int line = 0, col = 0;
  if (!location_of(st.message(), &line, &col)) return ::testing::AssertionFailure() << "no location: " << st.message();
  auto lines = lines_of(text);
  // The lexer skips a UTF-8 byte order mark: columns on line 1 count after it.
  std::size_t bom = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  if (line < 1 || static_cast<std::size_t>(line) > lines.size()) {
    return ::testing::AssertionFailure() << "line out of the text: " << st.message();
  }
  std::size_t len = lines[static_cast<std::size_t>(line - 1)].size() - (line == 1 ? bom : 0);
  if (col < 1 || static_cast<std::size_t>(col) > len + 1) {
    return ::testing::AssertionFailure() << "column out of line " << line << ": " << st.message();
  }
  return ::testing::AssertionSuccess();
}

// parse_bvh(text) fails with `code` at line:col, and the message contains `what`.
::testing::AssertionResult fails(std::string_view text, ErrorCode code, int line, int col, std::string_view what = "",
                                 const motion::BvhReadOptions& opt = {}) {
  auto r = parse_bvh(text, kName, opt);
  if (r.ok()) return ::testing::AssertionFailure() << "parsed, expected " << motion::error_code_name(code);
  const std::string& m = r.status().message();
  if (r.status().code() != code) {
    return ::testing::AssertionFailure() << "code " << motion::error_code_name(r.status().code()) << ", expected "
                                         << motion::error_code_name(code) << ": " << m;
  }
  int l = 0, c = 0;
  if (!location_of(m, &l, &c)) return ::testing::AssertionFailure() << "no '<name>:LINE:COL: ' prefix: " << m;
  if (l != line || c != col) {
    return ::testing::AssertionFailure() << "at " << l << ":" << c << ", expected " << line << ":" << col << ": " << m;
  }
  if (!what.empty() && m.find(what) == std::string::npos) {
    return ::testing::AssertionFailure() << "message lacks '" << what << "': " << m;
  }
  auto wf = well_formed_failure(text, r.status());
  if (!wf) return wf;
  return ::testing::AssertionSuccess() << m;
}

// Runs f() and returns the largest single allocation it made.
template <typename F>
std::size_t largest_allocation_in(F&& f) {
  g_largest_allocation.store(0);
  f();
  return g_largest_allocation.load();
}

// What f() allocated: how many requests, how many bytes in all, the largest.
struct Allocations {
  std::size_t count = 0;
  std::size_t bytes = 0;
  std::size_t largest = 0;
};
template <typename F>
Allocations allocations_in(F&& f) {
  g_allocations.store(0);
  g_allocated_bytes.store(0);
  g_largest_allocation.store(0);
  f();
  return {g_allocations.load(), g_allocated_bytes.load(), g_largest_allocation.load()};
}

// The allocations of parse_bvh(text) alone (fails() and its checks allocate too).
Allocations parse_allocations(std::string_view text) {
  return allocations_in([&] { (void)parse_bvh(text, kName); });
}

TEST(BvhMalformed, BaseFileParses) {
  auto r = parse_bvh(kBase, kName);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->frames, 2);
  EXPECT_EQ(r->channel_count(), 9);
  EXPECT_EQ(r->skeleton.node_count(), 3);
}

// ---- Empty, garbage, wrong sections ------------------------------------------

TEST(BvhMalformed, EmptyFile) { EXPECT_TRUE(fails("", ErrorCode::kUnexpectedEnd, 1, 1, "expected 'HIERARCHY'")); }

TEST(BvhMalformed, OnlyWhitespace) {
  EXPECT_TRUE(fails(" \t\r\n\n  ", ErrorCode::kUnexpectedEnd, 3, 3, "the end of the file"));
}

TEST(BvhMalformed, BinaryGarbageWithNul) {
  // Fixed bytes: the first token starts at line 2, column 3 and holds a NUL.
  const char bytes[] = {'\n', ' ', '\t', '\x7f', '\0', '\x01', '\xff', '\xfe', 'P', 'K', '\x03', '\x04', '\0', '\n'};
  std::string text(bytes, sizeof bytes);
  EXPECT_TRUE(fails(text, ErrorCode::kSyntax, 2, 3, "found '\\x7f\\x00\\x01\\xff\\xfePK\\x03\\x04\\x00'"));
}

TEST(BvhMalformed, RandomBytesNeverCrash) {
  std::mt19937 rng(20240611);
  for (int round = 0; round < 300; ++round) {
    std::string text(rng() % 2000, '\0');
    for (char& c : text) c = static_cast<char>(rng() & 0xff);
    auto r = parse_bvh(text, kName);
    ASSERT_TRUE(well_formed_failure(text, r.status())) << "round " << round;
  }
}

TEST(BvhMalformed, GarbageAfterHeader) {
  // A NUL inside the joint name: refused where it is.
  std::string text = with("ROOT Hips", std::string("ROOT Hi\0ps", 10));
  EXPECT_TRUE(fails(text, ErrorCode::kSyntax, 2, 8, "control character"));
}

TEST(BvhMalformed, MissingHierarchy) {
  EXPECT_TRUE(fails(with("HIERARCHY\n", ""), ErrorCode::kSyntax, 1, 1, "expected 'HIERARCHY'"));
}

TEST(BvhMalformed, LowercaseHierarchy) {
  EXPECT_TRUE(fails(with("HIERARCHY", "hierarchy"), ErrorCode::kSyntax, 1, 1, "found 'hierarchy'"));
}

TEST(BvhMalformed, MissingRoot) {
  EXPECT_TRUE(fails(with("ROOT Hips", "JOINT Hips"), ErrorCode::kSyntax, 2, 1, "expected 'ROOT'"));
}

TEST(BvhMalformed, HierarchyOnly) {
  EXPECT_TRUE(fails("HIERARCHY\n", ErrorCode::kUnexpectedEnd, 2, 1, "expected 'ROOT'"));
}

TEST(BvhMalformed, MissingMotion) {
  // The file ends after the hierarchy: reported at the end (line 16, column 1).
  std::string text = kBase.substr(0, kBase.find("MOTION\n"));
  EXPECT_TRUE(fails(text, ErrorCode::kUnexpectedEnd, 16, 1, "expected 'MOTION'"));
}

TEST(BvhMalformed, MotionMisspelt) {
  EXPECT_TRUE(fails(with("MOTION", "MOTIONS"), ErrorCode::kSyntax, 16, 1, "found 'MOTIONS'"));
}

TEST(BvhMalformed, RowsWithoutFramesLine) {
  EXPECT_TRUE(fails(with_motion("MOTION\n0 90 0 1 2 3 4 5 6\n"), ErrorCode::kSyntax, 17, 1, "expected 'Frames:'"));
}

TEST(BvhMalformed, FramesWithoutSpaceBeforeNumber) {
  // "Frames:10" is one token; no exporter we know writes it. Refused.
  EXPECT_TRUE(fails(with("Frames: 2", "Frames:2"), ErrorCode::kSyntax, 17, 1, "found 'Frames:2'"));
}

TEST(BvhMalformed, MissingFrameTimeLine) {
  EXPECT_TRUE(fails(with("Frame Time: 0.033333\n", ""), ErrorCode::kSyntax, 18, 1, "expected 'Frame Time:'"));
}

TEST(BvhMalformed, FrameTimeWithoutSpace) {
  EXPECT_TRUE(fails(with("Frame Time:", "FrameTime:"), ErrorCode::kSyntax, 18, 1, "found 'FrameTime:'"));
}

TEST(BvhMalformed, TextBetweenHierarchyAndMotion) {
  EXPECT_TRUE(fails(with("}\nMOTION", "}\nOFFSET 1 2 3\nMOTION"), ErrorCode::kSyntax, 16, 1, "found 'OFFSET'"));
}

// ---- Braces and nesting ------------------------------------------------------

TEST(BvhMalformed, MissingClosingBrace) {
  // The root's '}' is missing: MOTION arrives while Hips is open.
  EXPECT_TRUE(fails(with("  }\n}\nMOTION", "  }\nMOTION"), ErrorCode::kSyntax, 15, 1, "missing '}'"));
}

TEST(BvhMalformed, ExtraClosingBrace) {
  EXPECT_TRUE(fails(with("}\nMOTION", "}\n}\nMOTION"), ErrorCode::kSyntax, 16, 1, "found '}'"));
}

TEST(BvhMalformed, MissingOpeningBrace) {
  EXPECT_TRUE(fails(with("  JOINT Spine\n  {\n", "  JOINT Spine\n"), ErrorCode::kSyntax, 7, 5,
                    "expected '{' after JOINT Spine, found 'OFFSET'"));
}

TEST(BvhMalformed, BraceInsteadOfOffset) {
  EXPECT_TRUE(fails(with("{\n  OFFSET 0 0 0", "{\n{\n  OFFSET 0 0 0"), ErrorCode::kSyntax, 4, 1,
                    "expected 'OFFSET', found '{'"));
}

TEST(BvhMalformed, NestingHundredThousandDeep) {
  // Built here: ROOT then 100,000 nested JOINTs. Depth 256 (the root counts)
  // is the limit, so the 256th JOINT fails: line 6 + 4 * 255, column 1.
  auto nested = [](int depth) {
    std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
    for (int i = 1; i <= depth; ++i) text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
    for (int i = 0; i <= depth; ++i) text += "}\n";
    return text + "MOTION\nFrames: 1\nFrame Time: 1\n";
  };
  const std::string text = nested(100000);
  EXPECT_TRUE(fails(text, ErrorCode::kTooDeep, 6 + 4 * 255, 1, "nested more than 256 deep"));
  // The work stops at the limit: the same allocations (count and bytes) as a file
  // nested 300 deep, refused at the same place; work on the 4 MB past the limit (or a
  // copy of it) would show here. 285 allocations, 79,727 bytes (g++ 12, 2026-12).
  const Allocations deep = parse_allocations(text);
  const Allocations shallow = parse_allocations(nested(300));
  EXPECT_EQ(deep.count, shallow.count);
  EXPECT_EQ(deep.bytes, shallow.bytes);
  EXPECT_LT(deep.bytes, text.size() / 16);
}

TEST(BvhMalformed, NestingBeyondACustomLimit) {
  motion::BvhReadOptions opt;
  opt.max_depth = 2;  // ROOT and one level of JOINT
  std::string text =
      with("    End Site\n", "    JOINT Deeper\n    {\n      OFFSET 0 1 0\n      CHANNELS 0\n    }\n    End Site\n");
  EXPECT_TRUE(fails(text, ErrorCode::kTooDeep, 10, 5, "nested more than 2 deep", opt));
}

TEST(BvhMalformed, HundredThousandOpeningBraces) {
  std::string text = "HIERARCHY\nROOT a\n" + std::string(100000, '{');
  EXPECT_TRUE(fails(text, ErrorCode::kSyntax, 3, 2, "expected 'OFFSET', found '{{{{"));
}

TEST(BvhMalformed, TooManyNodes) {
  // 100,001 sibling joints under the root: the 100,000th (node 100,001) is refused.
  std::string text = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int i = 1; i <= 100001; ++i) text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\n";
  text += "}\nMOTION\nFrames: 1\nFrame Time: 1\n";
  // Node 100,001 is JOINT j100000, at line 6 + 5 * 99999: refused where its keyword is.
  EXPECT_TRUE(fails(text, ErrorCode::kLimit, 6 + 5 * 99999, 1, "more than 100000 joints"));
  // A lower limit counts End Sites too: Hips, Spine, then Spine's End Site is node 3.
  motion::BvhReadOptions opt;
  opt.max_nodes = 2;
  EXPECT_TRUE(fails(kBase, ErrorCode::kLimit, 10, 5, "more than 2 joints and End Sites", opt));
}

// ---- Channels ----------------------------------------------------------------

TEST(BvhMalformed, UnknownChannelName) {
  EXPECT_TRUE(fails(with("3 Zrotation Xrotation", "3 Zrotation Wrotation"), ErrorCode::kBadChannel, 9, 26,
                    "unknown channel 'Wrotation'"));
}

TEST(BvhMalformed, ChannelNameWrongCase) {
  EXPECT_TRUE(fails(with("6 Xposition", "6 xposition"), ErrorCode::kBadChannel, 5, 14, "unknown channel 'xposition'"));
}

TEST(BvhMalformed, ChannelCountAboveNames) {
  // CHANNELS 4 with 3 names: reported at the end of the line.
  EXPECT_TRUE(fails(with("CHANNELS 3 Zrotation", "CHANNELS 4 Zrotation"), ErrorCode::kBadChannel, 9, 45,
                    "CHANNELS says 4 but lists 3"));
}

TEST(BvhMalformed, ChannelCountBelowNames) {
  // CHANNELS 2 with 3 names: reported at the first name too many.
  EXPECT_TRUE(fails(with("CHANNELS 3 Zrotation", "CHANNELS 2 Zrotation"), ErrorCode::kBadChannel, 9, 36,
                    "lists more channel names: 'Yrotation'"));
}

TEST(BvhMalformed, ChannelsSeven) {
  std::string text = with("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",
                          "CHANNELS 7 Xposition Yposition Zposition Zrotation Xrotation Yrotation Xrotation");
  EXPECT_TRUE(fails(text, ErrorCode::kBadChannel, 5, 12, "from 0 to 6, found '7'"));
}

TEST(BvhMalformed, ChannelsNegative) {
  EXPECT_TRUE(fails(with("CHANNELS 3", "CHANNELS -3"), ErrorCode::kBadChannel, 9, 14, "found '-3'"));
}

TEST(BvhMalformed, ChannelsFractional) {
  EXPECT_TRUE(fails(with("CHANNELS 3", "CHANNELS 2.5"), ErrorCode::kBadChannel, 9, 14, "found '2.5'"));
}

TEST(BvhMalformed, ChannelsHuge) {
  // 1e300 must be range-checked before any integer conversion.
  EXPECT_TRUE(fails(with("CHANNELS 3", "CHANNELS 1e300"), ErrorCode::kBadChannel, 9, 14, "found '1e300'"));
}

TEST(BvhMalformed, ChannelsCountMissing) {
  EXPECT_TRUE(fails(with("CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS"), ErrorCode::kBadChannel, 9, 13,
                    "expected a channel count"));
}

TEST(BvhMalformed, ChannelsCountNotANumber) {
  // A word where a number belongs is kBadNumber, here as everywhere.
  EXPECT_TRUE(
      fails(with("CHANNELS 3 Zrotation", "CHANNELS Zrotation"), ErrorCode::kBadNumber, 9, 14, "found 'Zrotation'"));
}

TEST(BvhMalformed, PositionChannelTwice) {
  EXPECT_TRUE(fails(with("6 Xposition Yposition", "6 Xposition Xposition"), ErrorCode::kBadChannel, 5, 24,
                    "'Xposition' listed twice"));
}

TEST(BvhMalformed, MissingChannelsLine) {
  EXPECT_TRUE(fails(with("    CHANNELS 3 Zrotation Xrotation Yrotation\n", ""), ErrorCode::kSyntax, 9, 5,
                    "expected 'CHANNELS', found 'End'"));
}

// ---- Joints, End Sites, OFFSET -------------------------------------------------

TEST(BvhMalformed, DuplicateJointName) {
  EXPECT_TRUE(fails(with("JOINT Spine", "JOINT Hips"), ErrorCode::kDuplicateName, 6, 9, "duplicate joint name 'Hips'"));
}

TEST(BvhMalformed, JointNamedLikeAnEndSite) {
  // Spine's End Site is named Spine_end; a later joint may not take the name.
  std::string text =
      with("  }\n}\nMOTION", "  }\n  JOINT Spine_end\n  {\n    OFFSET 0 0 1\n    CHANNELS 0\n  }\n}\nMOTION");
  EXPECT_TRUE(fails(text, ErrorCode::kDuplicateName, 15, 9, "already the name of an End Site"));
}

TEST(BvhMalformed, EndSiteNamedLikeAJoint) {
  // A joint Spine_end exists before Spine's End Site: the End Site is refused where it starts.
  std::string text =
      with("    End Site\n", "    JOINT Spine_end\n    {\n      OFFSET 0 1 0\n      CHANNELS 0\n    }\n    End Site\n");
  EXPECT_TRUE(fails(text, ErrorCode::kDuplicateName, 15, 5, "would be named 'Spine_end'"));
}

TEST(BvhMalformed, MissingJointName) {
  EXPECT_TRUE(fails(with("JOINT Spine", "JOINT"), ErrorCode::kSyntax, 6, 8, "expected a joint name"));
}

TEST(BvhMalformed, JointNameIsABrace) {
  EXPECT_TRUE(fails(with("JOINT Spine\n  {", "JOINT {"), ErrorCode::kSyntax, 6, 9, "expected a joint name"));
}

TEST(BvhMalformed, EndSiteWithJointInside) {
  std::string text = with("      OFFSET 0 5 0\n", "      OFFSET 0 5 0\n      JOINT Tip\n");
  EXPECT_TRUE(fails(text, ErrorCode::kSyntax, 13, 7, "an End Site has only an OFFSET; found 'JOINT'"));
}

TEST(BvhMalformed, EndSiteWithChannels) {
  std::string text =
      with("      OFFSET 0 5 0\n", "      OFFSET 0 5 0\n      CHANNELS 3 Zrotation Xrotation Yrotation\n");
  EXPECT_TRUE(fails(text, ErrorCode::kSyntax, 13, 7, "found 'CHANNELS' inside it"));
}

TEST(BvhMalformed, TwoEndSites) {
  std::string text = with("    }\n  }\n}", "    }\n    End Site\n    {\n      OFFSET 0 1 0\n    }\n  }\n}");
  EXPECT_TRUE(fails(text, ErrorCode::kSyntax, 14, 5, "has a second End Site"));
}

TEST(BvhMalformed, TwoEndSitesSiteOnNextLine) {
  // "End" and "Site" on different lines: the location is still where "End" is.
  std::string text = with("    }\n  }\n}", "    }\n    End\n Site\n    {\n      OFFSET 0 1 0\n    }\n  }\n}");
  EXPECT_TRUE(fails(text, ErrorCode::kSyntax, 14, 5, "has a second End Site"));
}

TEST(BvhMalformed, EndWithoutSite) {
  EXPECT_TRUE(fails(with("End Site", "End Point"), ErrorCode::kSyntax, 10, 9, "expected 'Site' after 'End'"));
}

TEST(BvhMalformed, MissingOffset) {
  EXPECT_TRUE(fails(with("    OFFSET 0 10 0\n", ""), ErrorCode::kSyntax, 8, 5, "expected 'OFFSET', found 'CHANNELS'"));
}

TEST(BvhMalformed, OffsetWithTwoNumbers) {
  EXPECT_TRUE(
      fails(with("OFFSET 0 10 0", "OFFSET 0 10"), ErrorCode::kSyntax, 8, 16, "expected 3 numbers after OFFSET"));
}

TEST(BvhMalformed, OffsetWithFourNumbers) {
  EXPECT_TRUE(fails(with("OFFSET 0 10 0", "OFFSET 0 10 0 1"), ErrorCode::kSyntax, 8, 19,
                    "end of the line after the 3 OFFSET numbers, found '1'"));
}

TEST(BvhMalformed, OffsetNotANumber) {
  EXPECT_TRUE(fails(with("OFFSET 0 10 0", "OFFSET 0 ten 0"), ErrorCode::kBadNumber, 8, 14, "found 'ten'"));
}

TEST(BvhMalformed, OffsetNaN) {
  EXPECT_TRUE(fails(with("OFFSET 0 5 0", "OFFSET 0 nan 0"), ErrorCode::kBadNumber, 12, 16, "finite"));
}

TEST(BvhMalformed, OffsetCommaDecimal) {
  EXPECT_TRUE(fails(with("OFFSET 0 10 0", "OFFSET 0 10,5 0"), ErrorCode::kBadNumber, 8, 14, "found '10,5'"));
}

// ---- Numbers in motion rows ------------------------------------------------------

struct BadValue {
  const char* text;
  const char* what;
};

TEST(BvhMalformed, BadValuesInRows) {
  // Each replaces the 4th value of row 1 (line 19, column 8).
  const BadValue cases[] = {
      {"nan", "finite"},         {"NaN", "finite"},        {"-nan", "finite"},        {"inf", "finite"},
      {"-inf", "finite"},        {"infinity", "finite"},   {"1e999", "out of range"}, {"-1e999", "out of range"},
      {"1e400", "out of range"}, {"1.5x", "found '1.5x'"}, {"1,5", "found '1,5'"},    {"abc", "found 'abc'"},
      {"--1", "found '--1'"},    {"+-1", "found '+-1'"},   {"++1", "found '++1'"},    {"1e", "found '1e'"},
      {"1e+", "found '1e+'"},    {"0x10", "found '0x10'"}, {".", "found '.'"},        {"-", "found '-'"},
      {"+", "found '+'"},        {"1..2", "found '1..2'"}, {"1{", "found '1{'"},      {"\x01", "found '\\x01'"},
  };
  for (const BadValue& c : cases) {
    std::string text = with_motion(std::string("MOTION\nFrames: 2\nFrame Time: 0.033333\n0 90 0 ") + c.text +
                                   " 2 3 4 5 6\n0 90 0 1 2 3 4 5 6\n");
    EXPECT_TRUE(fails(text, ErrorCode::kBadNumber, 19, 8, c.what)) << "value '" << c.text << "'";
  }
}

TEST(BvhMalformed, NulInARow) {
  std::string text = with("0.5 90 0", std::string("0.5 \0 0", 7));
  EXPECT_TRUE(fails(text, ErrorCode::kBadNumber, 20, 5, "found '\\x00'"));
}

TEST(BvhMalformed, RowTooShort) {
  EXPECT_TRUE(fails(with("0.5 90 0 1 2 3 4 5 6", "0.5 90 0 1 2 3 4 5"), ErrorCode::kRowLength, 20, 19,
                    "frame 1 has 8 values; the hierarchy has 9 channels"));
}

TEST(BvhMalformed, RowTooLong) {
  EXPECT_TRUE(fails(with("0.5 90 0 1 2 3 4 5 6", "0.5 90 0 1 2 3 4 5 6 7"), ErrorCode::kRowLength, 20, 22,
                    "frame 1 has more than 9 values"));
}

TEST(BvhMalformed, EmptyRowIsSkippedButShortRowIsNot) {
  // A row of only spaces is a blank line (skipped); Frames then disagrees.
  EXPECT_TRUE(
      fails(with("0.5 90 0 1 2 3 4 5 6\n", "   \n"), ErrorCode::kFrameCount, 21, 1, "ends after 1 motion rows"));
}

TEST(BvhMalformed, ValuesWithoutChannels) {
  std::string text = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 1\nFrame Time: 1\n0\n";
  EXPECT_TRUE(fails(text, ErrorCode::kRowLength, 10, 1, "no channels"));
}

// ---- Frames and Frame Time -------------------------------------------------------

TEST(BvhMalformed, FramesMoreThanRows) {
  EXPECT_TRUE(fails(with("Frames: 2", "Frames: 3"), ErrorCode::kFrameCount, 21, 1,
                    "ends after 2 motion rows; 'Frames: 3' (line 17)"));
}

TEST(BvhMalformed, FramesFewerThanRows) {
  EXPECT_TRUE(
      fails(with("Frames: 2", "Frames: 1"), ErrorCode::kFrameCount, 20, 1, "more motion rows than 'Frames: 1'"));
}

TEST(BvhMalformed, FramesZero) {
  EXPECT_TRUE(fails(with("Frames: 2", "Frames: 0"), ErrorCode::kFrameCount, 17, 9, "at least one frame"));
}

TEST(BvhMalformed, FramesNegative) {
  EXPECT_TRUE(fails(with("Frames: 2", "Frames: -2"), ErrorCode::kFrameCount, 17, 9, "whole number, found '-2'"));
}

TEST(BvhMalformed, FramesFractional) {
  EXPECT_TRUE(fails(with("Frames: 2", "Frames: 1.5"), ErrorCode::kFrameCount, 17, 9, "whole number, found '1.5'"));
}

TEST(BvhMalformed, FramesNotANumber) {
  EXPECT_TRUE(fails(with("Frames: 2", "Frames: two"), ErrorCode::kBadNumber, 17, 9, "found 'two'"));
}

TEST(BvhMalformed, FramesMissing) {
  EXPECT_TRUE(
      fails(with("Frames: 2", "Frames:"), ErrorCode::kSyntax, 17, 8, "expected a number, found the end of the line"));
}

TEST(BvhMalformed, FrameTimeMissing) {
  EXPECT_TRUE(
      fails(with("Frame Time: 0.033333", "Frame Time:\t"), ErrorCode::kSyntax, 18, 13, "found the end of the line"));
  std::string text = kBase.substr(0, kBase.find("0.033333"));
  EXPECT_TRUE(fails(text, ErrorCode::kUnexpectedEnd, 18, 13, "expected a number, found the end of the file"));
}

TEST(BvhMalformed, FramesTrillionFailsFastWithoutAllocating) {
  std::string text = with("Frames: 2", "Frames: 1000000000000");
  std::size_t largest = largest_allocation_in(
      [&] { EXPECT_TRUE(fails(text, ErrorCode::kLimit, 17, 9, "1000000000000 is more than 2147483647")); });
  EXPECT_LT(largest, std::size_t{64} << 10);
  // Fails fast: no more allocations than the refusal of an honest claim one row short
  // ("Frames: 3"), so nothing that grows with the claim.
  const Allocations a = parse_allocations(text);
  const Allocations honest = parse_allocations(with("Frames: 2", "Frames: 3"));
  EXPECT_LE(a.count, honest.count);
  EXPECT_LE(a.bytes, honest.bytes);
}

TEST(BvhMalformed, FramesBeyondAnyInteger) {
  // 1e30 and 1e300 overflow every integer type: range-checked before conversion.
  EXPECT_TRUE(fails(with("Frames: 2", "Frames: 1e30"), ErrorCode::kLimit, 17, 9, "is more than 2147483647"));
  EXPECT_TRUE(fails(with("Frames: 2", "Frames: 1e300"), ErrorCode::kLimit, 17, 9, "is more than 2147483647"));
  EXPECT_TRUE(fails(with("Frames: 2", "Frames: 2147483648"), ErrorCode::kLimit, 17, 9, "2147483648"));
}

TEST(BvhMalformed, FramesAtTheLimitWithTwoRowsAllocatesOnlyForTheRows) {
  std::string text = with("Frames: 2", "Frames: 2147483647");
  std::size_t largest = largest_allocation_in([&] {
    EXPECT_TRUE(fails(text, ErrorCode::kFrameCount, 21, 1, "ends after 2 motion rows; 'Frames: 2147483647'"));
  });
  EXPECT_LT(largest, std::size_t{64} << 10);
  // Work for the two rows there are: the allocations of the same refusal for an honest
  // claim one row short ("Frames: 3"), the longer number in the message aside; not
  // requests that grow with the claimed 2^31-1 rows.
  const Allocations a = parse_allocations(text);
  const Allocations honest = parse_allocations(with("Frames: 2", "Frames: 3"));
  EXPECT_EQ(a.count, honest.count);
  EXPECT_LE(a.bytes, honest.bytes + 64);
}

TEST(BvhMalformed, AllocationTrackerSeesTheReader) {
  // The check above is only worth something if the reader's allocations pass
  // through the replaced operator new: 10,000 backed rows reserve 720,000 bytes.
  std::string text = with_motion("MOTION\nFrames: 10000\nFrame Time: 1\n");
  for (int i = 0; i < 10000; ++i) text += "0 90 0 1 2 3 4 5 6\n";
  std::size_t largest = largest_allocation_in([&] { EXPECT_TRUE(parse_bvh(text, kName).ok()); });
  EXPECT_GE(largest, std::size_t{10000} * 9 * sizeof(double));
}

TEST(BvhMalformed, FrameTimeZero) {
  EXPECT_TRUE(fails(with("Frame Time: 0.033333", "Frame Time: 0"), ErrorCode::kFrameTime, 18, 13, "must be positive"));
}

TEST(BvhMalformed, FrameTimeNegativeZero) {
  EXPECT_TRUE(fails(with("Frame Time: 0.033333", "Frame Time: -0"), ErrorCode::kFrameTime, 18, 13, "found '-0'"));
}

TEST(BvhMalformed, FrameTimeNegative) {
  EXPECT_TRUE(
      fails(with("Frame Time: 0.033333", "Frame Time: -0.033333"), ErrorCode::kFrameTime, 18, 13, "found '-0.033333'"));
}

TEST(BvhMalformed, FrameTimeUnderflowsToZero) {
  EXPECT_TRUE(
      fails(with("Frame Time: 0.033333", "Frame Time: 1e-400"), ErrorCode::kFrameTime, 18, 13, "found '1e-400'"));
}

TEST(BvhMalformed, FrameTimeNaNAndInfinity) {
  // Not finite: the number itself is refused (kBadNumber), as in every field.
  EXPECT_TRUE(fails(with("Frame Time: 0.033333", "Frame Time: nan"), ErrorCode::kBadNumber, 18, 13, "finite"));
  EXPECT_TRUE(fails(with("Frame Time: 0.033333", "Frame Time: inf"), ErrorCode::kBadNumber, 18, 13, "finite"));
  EXPECT_TRUE(fails(with("Frame Time: 0.033333", "Frame Time: 1e999"), ErrorCode::kBadNumber, 18, 13, "out of range"));
}

TEST(BvhMalformed, FrameTimeTrailingGarbage) {
  EXPECT_TRUE(
      fails(with("Frame Time: 0.033333", "Frame Time: 0.033333 fps"), ErrorCode::kSyntax, 18, 22, "found 'fps'"));
}

// ---- Truncated files -----------------------------------------------------------

TEST(BvhMalformed, CutInTheMiddleOfTheHierarchy) {
  // Cut after "  JOINT Spine\n  {\n    OFF": the token 'OFF' is not OFFSET.
  std::string text = kBase.substr(0, kBase.find("OFFSET 0 10 0") + 3);
  EXPECT_TRUE(fails(text, ErrorCode::kSyntax, 8, 5, "expected 'OFFSET', found 'OFF'"));
  // Cut after a joint's '{': the end of the input.
  text = kBase.substr(0, kBase.find("    OFFSET 0 10 0"));
  EXPECT_TRUE(fails(text, ErrorCode::kUnexpectedEnd, 8, 1, "expected 'OFFSET', found the end of the file"));
  // Cut inside an OFFSET line.
  text = kBase.substr(0, kBase.find("OFFSET 0 10 0") + 9);
  EXPECT_TRUE(fails(text, ErrorCode::kUnexpectedEnd, 8, 14, "expected 3 numbers after OFFSET, found 1"));
  // Cut inside a CHANNELS line.
  text = kBase.substr(0, kBase.find("Xrotation Yrotation\n    End") + 9);
  EXPECT_TRUE(fails(text, ErrorCode::kUnexpectedEnd, 9, 35, "CHANNELS says 3 but lists 2"));
  // Cut between joints.
  text = kBase.substr(0, kBase.find("    End Site"));
  EXPECT_TRUE(fails(text, ErrorCode::kUnexpectedEnd, 10, 1, "the file ends inside joint 'Spine'"));
}

TEST(BvhMalformed, CutInTheMiddleOfANumber) {
  // The last row cut inside its 7th value's exponent: "4e" is not a number.
  std::string text = with("0.5 90 0 1 2 3 4 5 6\n", "0.5 90 0 1 2 3 4e");
  EXPECT_TRUE(fails(text, ErrorCode::kBadNumber, 20, 16, "found '4e'"));
  // Cut after "0.": a number, but the row is short.
  text = with("0.5 90 0 1 2 3 4 5 6\n", "0.");
  EXPECT_TRUE(fails(text, ErrorCode::kRowLength, 20, 3, "frame 1 has 1 values"));
  // Cut inside "Frame Time: 0.03": the row is missing.
  text = kBase.substr(0, kBase.find("0.033333") + 4);
  EXPECT_TRUE(fails(text, ErrorCode::kFrameCount, 18, 17, "ends after 0 motion rows"));
}

TEST(BvhMalformed, EveryTruncationFailsCleanly) {
  // Every prefix of kBase either parses (only cuts inside or after the last
  // row can) or fails with a location inside the prefix.
  for (std::size_t n = 0; n < kBase.size(); ++n) {
    std::string text = kBase.substr(0, n);
    auto r = parse_bvh(text, kName);
    if (r.ok()) {
      EXPECT_GE(n, kBase.find("0.5 90")) << "prefix of " << n << " bytes parsed";
      continue;
    }
    ASSERT_TRUE(well_formed_failure(text, r.status())) << "prefix of " << n << " bytes";
  }
}

TEST(BvhMalformed, RandomMutationsFailCleanly) {
  std::mt19937 rng(7);
  const char alphabet[] = " \t\r\n{}-+.e0123456789:xN\0\xff";
  int parsed = 0;
  for (int round = 0; round < 5000; ++round) {
    std::string text = kBase;
    int edits = 1 + static_cast<int>(rng() % 3);
    for (int e = 0; e < edits; ++e) {
      std::size_t at = rng() % text.size();
      char c = alphabet[rng() % (sizeof alphabet - 1)];
      switch (rng() % 3) {
        case 0: text[at] = c; break;
        case 1: text.insert(at, 1, c); break;
        default: text.erase(at, 1); break;
      }
    }
    auto r = parse_bvh(text, kName);
    if (r.ok()) {
      ++parsed;
      EXPECT_EQ(r->values.size(), static_cast<std::size_t>(r->frames) * static_cast<std::size_t>(r->channel_count()));
      for (double v : r->values) ASSERT_TRUE(std::isfinite(v));
      continue;
    }
    ASSERT_TRUE(well_formed_failure(text, r.status())) << "round " << round;
  }
  EXPECT_GT(parsed, 0);  // some edits (a digit for a digit) keep the file valid
}

TEST(BvhMalformed, CarriageReturnOnlyLineEnds) {
  // Old Mac line ends: the whole file is one line; the joint name holds a CR.
  std::string text = kBase;
  for (char& c : text) c = c == '\n' ? '\r' : c;
  EXPECT_TRUE(fails(text, ErrorCode::kSyntax, 1, 20, "carriage return inside a joint name"));
}

TEST(BvhMalformed, SourceNameIsThePrefix) {
  auto r = parse_bvh("", "walk.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message().rfind("walk.bvh:1:1: ", 0), 0u) << r.status().message();
  auto f = motion::read_bvh_file("/nonexistent/dir/none.bvh");
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.status().code(), ErrorCode::kIo);
}

// ===== Dialects that must parse =================================================

Clip parse_ok(std::string_view text, const motion::BvhReadOptions& opt = {}) {
  auto r = parse_bvh(text, kName, opt);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return r.ok() ? std::move(r).value() : Clip();
}

// Values of kBase's two rows.
const std::vector<double> kBaseValues = {0, 90, 0, 1, 2, 3, 4, 5, 6, 0.5, 90, 0, 1, 2, 3, 4, 5, 6};

std::string replace_all(std::string s, std::string_view from, std::string_view to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

TEST(BvhDialects, TabsInsteadOfSpaces) {
  std::string text = replace_all(replace_all(kBase, "  ", "\t"), " ", "\t");
  // "End\tSite" and "Frame\tTime:" too: both are two tokens.
  Clip c = parse_ok(text);
  EXPECT_EQ(c.values, kBaseValues);
  EXPECT_EQ(c.skeleton.nodes[1].name, "Spine");
}

TEST(BvhDialects, ManySpacesAndTrailingWhitespace) {
  std::string text = replace_all(kBase, " ", "   ");
  text = replace_all(text, "\n", " \t \n");
  Clip c = parse_ok(text);
  EXPECT_EQ(c.values, kBaseValues);
  EXPECT_EQ(c.skeleton.nodes[0].name, "Hips");  // trailing blanks are not part of the name
}

TEST(BvhDialects, CrLf) {
  Clip c = parse_ok(replace_all(kBase, "\n", "\r\n"));
  EXPECT_EQ(c.values, kBaseValues);
  EXPECT_EQ(c.skeleton.nodes[1].name, "Spine");
  EXPECT_DOUBLE_EQ(c.frame_time, 0.033333);
}

TEST(BvhDialects, CrLfErrorsKeepColumns) {
  EXPECT_TRUE(fails(replace_all(with("Frames: 2", "Frames: 3"), "\n", "\r\n"), ErrorCode::kFrameCount, 21, 1));
  EXPECT_TRUE(fails(replace_all(with("OFFSET 0 10 0", "OFFSET 0 10"), "\n", "\r\n"), ErrorCode::kSyntax, 8, 17));
}

TEST(BvhDialects, FramesLabelVariants) {
  EXPECT_EQ(parse_ok(with("Frames: 2", "Frames:\t2")).frames, 2);
  EXPECT_EQ(parse_ok(with("Frames: 2", "Frames :\t 2")).frames, 2);  // accepted: "Frames :" (a space before ':')
  EXPECT_EQ(parse_ok(with("Frames: 2", "Frames:    2   ")).frames, 2);
  EXPECT_EQ(parse_ok(with("Frame Time:", "Frame Time :")).frames, 2);
  EXPECT_EQ(parse_ok(with("Frame Time: ", "Frame Time:\t")).frames, 2);
  EXPECT_EQ(parse_ok(with("Frames: 2", "Frames: 2.0")).frames, 2);  // a whole number, even if written so
  EXPECT_EQ(parse_ok(with("Frames: 2", "Frames: +2")).frames, 2);
}

TEST(BvhDialects, NumberForms) {
  std::string text = with_motion(
      "MOTION\nFrames: 1\nFrame Time: .0083333\n"
      "1e-5 5.1072e-06 -0 .5 +3 7 -.25 5. 1E3\n");
  Clip c = parse_ok(text);
  ASSERT_EQ(c.values.size(), 9u);
  EXPECT_EQ(c.frame_time, 0.0083333);
  EXPECT_EQ(c.values[0], 1e-5);
  EXPECT_EQ(c.values[1], 5.1072e-06);
  EXPECT_EQ(c.values[2], 0.0);
  EXPECT_TRUE(std::signbit(c.values[2]));  // "-0" stays negative zero
  EXPECT_EQ(c.values[3], 0.5);
  EXPECT_EQ(c.values[4], 3.0);
  EXPECT_EQ(c.values[5], 7.0);
  EXPECT_EQ(c.values[6], -0.25);
  EXPECT_EQ(c.values[7], 5.0);
  EXPECT_EQ(c.values[8], 1000.0);
}

TEST(BvhDialects, ExtremeButFiniteNumbers) {
  std::string text = with_motion(
      "MOTION\nFrames: 1\nFrame Time: 1e-3\n"
      "1e-400 -1e-400 4e-320 1.7976931348623157e308 -1.7976931348623157e308 0.000000000000000000000000000001e-300 "
      "123456789012345678901234567890 2.2250738585072014e-308 -0.0e-999\n");
  Clip c = parse_ok(text);
  ASSERT_EQ(c.values.size(), 9u);
  EXPECT_EQ(c.values[0], 0.0);  // underflow rounds to zero
  EXPECT_FALSE(std::signbit(c.values[0]));
  EXPECT_EQ(c.values[1], 0.0);
  EXPECT_TRUE(std::signbit(c.values[1]));  // of the same sign
  EXPECT_EQ(c.values[2], 4e-320);          // subnormals are kept
  EXPECT_EQ(c.values[3], 1.7976931348623157e308);
  EXPECT_EQ(c.values[4], -1.7976931348623157e308);
  EXPECT_EQ(c.values[5], 0.0);
  EXPECT_EQ(c.values[6], 123456789012345678901234567890.0);
  EXPECT_EQ(c.values[7], 2.2250738585072014e-308);
  EXPECT_TRUE(std::signbit(c.values[8]));
}

TEST(BvhDialects, OverflowNeedsNoExponentToBeRefused) {
  // 310 digits: beyond the double range without an 'e'.
  std::string big = "1" + std::string(309, '0');
  std::string text = with("0.5 90 0", "0.5 " + big + " 0");
  EXPECT_TRUE(fails(text, ErrorCode::kBadNumber, 20, 5, "out of range"));
  // And a long run of leading zeros after the point, then a big exponent: finite.
  Clip c = parse_ok(with("0.5 90 0", "0.5 0." + std::string(400, '0') + "9e410 0"));
  EXPECT_EQ(c.values[10], 9e9);
}

TEST(BvhDialects, SeveralRoots) {
  std::string second = "ROOT Prop\n{\n\tOFFSET 1 2 3\n\tCHANNELS 3 Xposition Yposition Zposition\n}\n";
  std::string text = with("}\nMOTION", "}\n" + second + "MOTION");
  text = replace_all(text, "4 5 6\n", "4 5 6 7 8 9\n");
  Clip c = parse_ok(text);
  EXPECT_EQ(c.skeleton.roots().size(), 2u);
  EXPECT_EQ(c.channel_count(), 12);
  EXPECT_EQ(c.skeleton.nodes[3].name, "Prop");
  EXPECT_EQ(c.skeleton.nodes[3].parent, -1);
  EXPECT_EQ(c.values[11], 9.0);
}

TEST(BvhDialects, AnyChannelCountOnAnyJoint) {
  const char* names[] = {"Yrotation", "Xposition", "Zrotation", "Zposition", "Xrotation", "Yposition"};
  for (int root_n = 0; root_n <= 6; ++root_n) {
    for (int joint_n = 0; joint_n <= 6; ++joint_n) {
      std::string rc = "CHANNELS " + std::to_string(root_n);
      for (int i = 0; i < root_n; ++i) rc += std::string(" ") + names[i];
      std::string jc = "CHANNELS " + std::to_string(joint_n);
      for (int i = 0; i < joint_n; ++i) jc += std::string(" ") + names[(i + 3) % 6];
      std::string text = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n" + rc + "\nJOINT j\n{\nOFFSET 0 1 0\n" + jc +
                         "\n}\n}\nMOTION\nFrames: 2\nFrame Time: 0.5\n";
      std::string row;
      for (int i = 0; i < root_n + joint_n; ++i) row += std::to_string(i) + (i + 1 < root_n + joint_n ? " " : "");
      text += row + "\n" + row + "\n";
      auto r = parse_bvh(text, kName);
      ASSERT_TRUE(r.ok()) << root_n << "/" << joint_n << ": " << r.status().message();
      EXPECT_EQ(r->channel_count(), root_n + joint_n);
      EXPECT_EQ(r->frames, 2);
      EXPECT_EQ(r->values.size(), static_cast<std::size_t>(2 * (root_n + joint_n)));
      ASSERT_EQ(r->skeleton.nodes[1].channels.size(), static_cast<std::size_t>(joint_n));
      for (int i = 0; i < joint_n; ++i) {
        EXPECT_STREQ(motion::channel_name(r->skeleton.nodes[1].channels[static_cast<std::size_t>(i)]),
                     names[(i + 3) % 6]);
      }
    }
  }
}

TEST(BvhDialects, NoChannelsAtAll) {
  // No channels, Frames: 3 and no rows: three empty frames.
  std::string text = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 3\nFrame Time: 1\n\n\n";
  Clip c = parse_ok(text);
  EXPECT_EQ(c.frames, 3);
  EXPECT_TRUE(c.values.empty());
}

TEST(BvhDialects, RotationRepeatedIsAccepted) {
  // Only position axes must be distinct; a repeated rotation axis composes.
  Clip c = parse_ok(with("CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 3 Zrotation Xrotation Zrotation"));
  EXPECT_EQ(c.skeleton.nodes[1].channels[2], motion::Channel::kZrotation);
}

TEST(BvhDialects, JointNames) {
  std::string text = with("ROOT Hips", "ROOT mixamorig:Hips");
  text = with(text, "JOINT Spine", "JOINT Left Upper.Arm-01 (copy)");
  Clip c = parse_ok(text);
  EXPECT_EQ(c.skeleton.nodes[0].name, "mixamorig:Hips");
  EXPECT_EQ(c.skeleton.nodes[1].name, "Left Upper.Arm-01 (copy)");
  EXPECT_EQ(c.skeleton.nodes[2].name, "Left Upper.Arm-01 (copy)_end");
  EXPECT_EQ(c.skeleton.find("mixamorig:Hips"), 0);
}

TEST(BvhDialects, BraceOnTheNameLine) {
  std::string text = replace_all(replace_all(kBase, "Hips\n{", "Hips {"), "Spine\n  {", "Spine{");
  text = replace_all(text, "End Site\n    {", "End Site {");
  Clip c = parse_ok(text);
  EXPECT_EQ(c.skeleton.nodes[0].name, "Hips");
  EXPECT_EQ(c.skeleton.nodes[1].name, "Spine");
  EXPECT_EQ(c.values, kBaseValues);
}

TEST(BvhDialects, LeafJointWithoutEndSite) {
  Clip c = parse_ok(with("    End Site\n    {\n      OFFSET 0 5 0\n    }\n", ""));
  EXPECT_EQ(c.skeleton.node_count(), 2);
  EXPECT_EQ(c.skeleton.end_effectors(), std::vector<int>{1});
}

TEST(BvhDialects, EndEffectors) {
  // Spine's children are all End Sites, Hips has a joint child; a root with no
  // children at all is an end effector too.
  std::string text = with("}\nMOTION", "}\nROOT Lone\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION");
  Clip c = parse_ok(text);
  EXPECT_EQ(c.skeleton.end_effectors(), (std::vector<int>{1, 3}));
}

TEST(BvhDialects, BlankLinesBetweenRows) {
  Clip c = parse_ok(with("0.5 90 0", "\n\n \t \r\n0.5 90 0"));
  EXPECT_EQ(c.values, kBaseValues);
}

TEST(BvhDialects, NoNewlineAtTheEnd) {
  std::string text = kBase.substr(0, kBase.size() - 1);
  Clip c = parse_ok(text);
  EXPECT_EQ(c.values, kBaseValues);
  Clip d = parse_ok(text + " \t");
  EXPECT_EQ(d.values, kBaseValues);
}

TEST(BvhDialects, ByteOrderMark) {
  Clip c = parse_ok("\xEF\xBB\xBF" + kBase);
  EXPECT_EQ(c.values, kBaseValues);
  EXPECT_TRUE(fails("\xEF\xBB\xBFhierarchy", ErrorCode::kSyntax, 1, 1, "found 'hierarchy'"));
}

TEST(BvhDialects, LeadingIndentOnRows) {
  Clip c = parse_ok(replace_all(replace_all(kBase, "\n0 90", "\n\t0 90"), "\n0.5", "\n    0.5"));
  EXPECT_EQ(c.values, kBaseValues);
}

TEST(BvhDialects, PositionRule) {
  // Non-root joints with position channels that repeat their OFFSET: replace.
  std::string text = with(with_motion(""), "CHANNELS 3 Zrotation Xrotation Yrotation",
                          "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation");
  std::string repeat = text + "MOTION\nFrames: 1\nFrame Time: 1\n0 90 0 1 2 3 0.0005 10.01 0 4 5 6\n";
  std::string moved = text + "MOTION\nFrames: 1\nFrame Time: 1\n0 90 0 1 2 3 0 0 0 4 5 6\n";
  EXPECT_EQ(parse_ok(repeat).position_rule, motion::PositionRule::kReplace);
  EXPECT_EQ(parse_ok(moved).position_rule, motion::PositionRule::kAdd);
  // Only the root has position channels: add.
  EXPECT_EQ(parse_ok(kBase).position_rule, motion::PositionRule::kAdd);
  // The option overrides the rule.
  motion::BvhReadOptions opt;
  opt.position_rule = motion::PositionRule::kAdd;
  EXPECT_EQ(parse_ok(repeat, opt).position_rule, motion::PositionRule::kAdd);
  opt.position_rule = motion::PositionRule::kReplace;
  EXPECT_EQ(parse_ok(kBase, opt).position_rule, motion::PositionRule::kReplace);
}

TEST(BvhDialects, DeepButAllowedHierarchyRoundTrips) {
  // 3,000 nested joints with max_depth raised: the reader and the writer run
  // without recursion, and the text comes back the same.
  motion::BvhReadOptions opt;
  opt.max_depth = 5000;
  std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 1 Zrotation\n";
  for (int i = 1; i < 3000; ++i) text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
  text += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int i = 0; i < 3000; ++i) text += "}\n";
  text += "MOTION\nFrames: 1\nFrame Time: 1\n-0\n";
  Clip c = parse_ok(text, opt);
  ASSERT_EQ(c.skeleton.node_count(), 3001);
  std::string written = motion::format_bvh(c);
  auto again = parse_bvh(written, kName, opt);
  ASSERT_TRUE(again.ok()) << again.status().message();
  EXPECT_TRUE(again->skeleton.same_as(c.skeleton));
  EXPECT_TRUE(std::signbit(again->values[0]));
  EXPECT_EQ(motion::format_bvh(*again), written);
}

}  // namespace
