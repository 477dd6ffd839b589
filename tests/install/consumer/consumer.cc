// A program built against the installed codec library (tests/install/install_test.py):
// with find_package(motion) and with pkg-config motion. It round-trips a generated clip
// through BVH text and a max-error stream and checks the bound; exit 0 when it held.
#include <cstdio>
#include <cstring>
#include <string>

#include "motion/bvh.h"
#include "motion/codec.h"
#include "motion/metrics.h"
#include "motion/synth.h"
#include "motion/version.h"

int main(int argc, char** argv) {
  const char* want_version = argc > 1 ? argv[1] : "";
  if (std::strcmp(motion::version_string(), want_version) != 0) {
    std::fprintf(stderr, "version_string() is '%s', want '%s'\n", motion::version_string(), want_version);
    return 1;
  }
  const motion::Clip clip = motion::synth_clip(motion::SynthStyle::kCmu, motion::SynthAction::kWalk, 60);
  auto parsed = motion::parse_bvh(motion::format_bvh(clip), "consumer.bvh");
  if (!parsed.ok()) {
    std::fprintf(stderr, "parse_bvh: %s\n", parsed.status().to_string().c_str());
    return 1;
  }
  motion::EncodeOptions options;
  options.max_error = 0.05;
  motion::EncodeReport report;
  auto stream = motion::encode_clip(*parsed, options, &report);
  if (!stream.ok()) {
    std::fprintf(stderr, "encode_clip: %s\n", stream.status().to_string().c_str());
    return 1;
  }
  auto decoded = motion::decode_stream(stream->data(), stream->size());
  if (!decoded.ok()) {
    std::fprintf(stderr, "decode_stream: %s\n", decoded.status().to_string().c_str());
    return 1;
  }
  auto errors = motion::compare_clips(*parsed, *decoded);
  if (!errors.ok()) {
    std::fprintf(stderr, "compare_clips: %s\n", errors.status().to_string().c_str());
    return 1;
  }
  // A corrupt stream is an error with a message, not a crash.
  const std::uint8_t junk[8] = {'n', 'o', 't', ' ', 'a', 'm', 'o', 't'};
  auto bad = motion::decode_stream(junk, sizeof junk);
  std::printf("motion %s: %d frames, %s, %zu bytes, max error %.4f (bound 0.05); junk: %s\n", motion::version_string(),
              decoded->frames, motion::codec_name(options.codec), stream->size(), errors->max_position_error,
              bad.ok() ? "decoded" : bad.status().to_string().c_str());
  return errors->max_position_error <= 0.05 && !bad.ok() ? 0 : 1;
}
