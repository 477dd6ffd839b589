// Inputs the fuzz targets (fuzz/, docs/reliability.md) found to break a
// promise, kept so that they stay fixed: each test rebuilds the input (a
// small synthetic clip, or bytes inline) and checks the behaviour the fix
// gave, or the error code the input must keep failing with.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "motion/bvh.h"
#include "motion/codec.h"
#include "test_support.h"

namespace {

using motion::Channel;

// fuzz_roundtrip: a progressive (DWT, FKBC) stream of a skeleton without
// channels decoded to 0 frames, since the decoder counted a segment's frames
// from its track signals, of which there are none (api/decode_stream.cc).
TEST(FuzzRegression, ProgressiveClipWithoutChannelsKeepsItsFrames) {
  motion::Skeleton sk;
  motion_test::add_joint(&sk, "j0", -1, -33.37, -20, 12.63, {});
  motion_test::add_end_site(&sk, 0, 6, -36.286, -7);
  motion::Clip clip = motion_test::make_clip(sk, std::vector<std::vector<double>>(204));
  for (motion::CodecId codec : {motion::CodecId::kDwt, motion::CodecId::kFkbc}) {
    motion::EncodeOptions o;
    o.codec = codec;
    o.mode = motion::CodingMode::kStep;
    o.step = 0.00182299;
    o.segment = 320;
    o.levels = 4;
    motion::StatusOr<std::vector<std::uint8_t>> s = motion::encode_clip(clip, o);
    ASSERT_TRUE(s.ok()) << s.status().message();
    motion::StatusOr<motion::Clip> back = motion::decode_stream(s->data(), s->size());
    ASSERT_TRUE(back.ok()) << back.status().message();
    EXPECT_EQ(back->frames, 204) << motion::codec_name(codec);
    motion::StatusOr<motion::Clip> range = motion::decode_stream_range(s->data(), s->size(), 10, 19);
    ASSERT_TRUE(range.ok()) << range.status().message();
    EXPECT_EQ(range->frames, 10);
    motion::StatusOr<motion::Clip> level = motion::decode_stream_level(s->data(), s->size(), 2, 0, 203);
    ASSERT_TRUE(level.ok()) << level.status().message();
    EXPECT_EQ(level->frames, 51);  // frames 0, 4, ..., 200
  }
}

// fuzz_bvh: "JOINT child3{ {" was read as the name "child3{" and the block's
// brace, and format_bvh printed "JOINT child3{", which reads back as "child3"
// and a brace: the printed file no longer parsed (bvh/bvh_reader.cc). A name
// ending in '{' is now refused where that '{' stands.
TEST(FuzzRegression, JointNameEndingInBraceIsRefused) {
  const std::string body = "OFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n";
  for (const char* line : {"ROOT a{ {", "ROOT a{{", "ROOT a{\t{"}) {
    const std::string text = std::string("HIERARCHY\n") + line + "\n" + body;
    motion::StatusOr<motion::Clip> clip = motion::parse_bvh(text);
    ASSERT_FALSE(clip.ok()) << line;
    EXPECT_EQ(clip.status().code(), motion::ErrorCode::kSyntax) << line;
    EXPECT_EQ(clip.status().message(), "<bvh>:2:7: a joint name may not end with '{'") << line;
  }
  // The brace on the name line, or on a line of its own, still opens the block.
  for (const std::string head : {"HIERARCHY\nROOT a {\n", "HIERARCHY\nROOT a\n{\n"}) {
    motion::StatusOr<motion::Clip> clip = motion::parse_bvh(head + body);
    ASSERT_TRUE(clip.ok()) << clip.status().message();
    EXPECT_EQ(clip->skeleton.nodes[0].name, "a");
    motion::StatusOr<motion::Clip> again = motion::parse_bvh(motion::format_bvh(*clip));
    ASSERT_TRUE(again.ok()) << again.status().message();
  }
}

}  // namespace
