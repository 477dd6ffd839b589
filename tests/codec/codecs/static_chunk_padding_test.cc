// Static motion codes more values per byte than the reader's limit allows
// (docs/format.md 4: frames x max(1, channels) <= 728 x size + 65536); every
// encoder pads such chunks with bytes its decoder never reads, so what it
// writes is always a stream the reader takes. FKBC and DWT wrote streams their
// own reader refused ("chunk 1 claims 200 frames, more than its 30 bytes can
// hold"), found by the hostile-input suite (docs/reliability.md).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "motion/codec.h"
#include "test_support.h"

namespace motion {
namespace {

// A chain of `joints` 3-channel joints, every value 0, `frames` frames.
Clip static_chain(int joints, int frames) {
  Skeleton sk;
  const std::vector<Channel> rot = {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  int parent = -1;
  for (int j = 0; j < joints; ++j) parent = motion_test::add_joint(&sk, "j" + std::to_string(j), parent, 0, 1, 0, rot);
  motion_test::add_end_site(&sk, parent, 0, 1, 0);
  return motion_test::make_clip(
      sk, std::vector<std::vector<double>>(static_cast<std::size_t>(frames), std::vector<double>(3 * joints, 0.0)));
}

TEST(StaticChunkPadding, EveryCodecWritesAStreamItsReaderTakesForStaticWideMotion) {
  const Clip clip = static_chain(256, 200);
  for (CodecId codec : {CodecId::kSpblf, CodecId::kIkbp, CodecId::kFkbc, CodecId::kIbkf, CodecId::kDwt}) {
    SCOPED_TRACE(codec_name(codec));
    EncodeOptions o;
    o.codec = codec;
    o.mode = CodingMode::kStep;
    o.step = 1.0;
    o.segment = 256;
    StatusOr<std::vector<std::uint8_t>> s = encode_clip(clip, o);
    ASSERT_TRUE(s.ok()) << s.status().message();
    StatusOr<StreamInfo> info = read_stream_info(s->data(), s->size());
    ASSERT_TRUE(info.ok()) << info.status().message();
    for (const ChunkInfo& c : info->chunks) {
      EXPECT_LE(static_cast<std::uint64_t>(c.frames) * 768, 728 * std::uint64_t{c.size} + 65536);
    }
    StatusOr<Clip> back = decode_stream(s->data(), s->size());
    ASSERT_TRUE(back.ok()) << back.status().message();
    EXPECT_EQ(back->frames, clip.frames);
  }
}

}  // namespace
}  // namespace motion
