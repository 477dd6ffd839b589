// motion demo [DIR]: the main job on the bundled default clips.
//
// Generates the built-in clips (motion/synth.h) as BVH files in DIR (default
// build/demo), reads each back, writes it again, checks that the values
// survive exactly, encodes each losslessly (checking the decode is bit exact)
// and with IKBP at the default error bound, and prints a per-clip table; then
// imports them into DIR/library.db and runs the example queries (demo_library.h).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "cli.h"
#include "demo_library.h"
#include "motion/codec.h"
#include "motion/kinematics.h"
#include "motion/synth.h"

namespace motion::cli {
namespace {

bool same_values(const Clip& a, const Clip& b) {
  return a.values.size() == b.values.size() &&
         (a.values.empty() || std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)) == 0);
}

}  // namespace

int run_demo(const Args& args) {
  const std::string dir = args.positional.empty() ? "build/demo" : args.positional[0];
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return fail(Status(ErrorCode::kIo, dir + ": cannot create directory: " + ec.message()));
  std::printf("%-14s %7s %7s %9s %9s %10s %8s %10s %10s %10s %10s  %s\n", "clip", "frames", "joints", "channels",
              "height", "bytes", "rule", "lossless", "ikbp", "bound", "max_error", "round trip");
  int failures = 0;
  std::vector<std::string> written;
  for (const SynthClip& s : builtin_clips()) {
    const std::string path = dir + "/" + s.name + ".bvh";
    written.push_back(path);
    MOTION_RETURN_IF_ERROR_CLI(write_bvh_file(s.clip, path));
    StatusOr<Clip> back = read_bvh_file(path);
    if (!back.ok()) return fail(back.status());
    const std::string again = path + ".copy";
    MOTION_RETURN_IF_ERROR_CLI(write_bvh_file(*back, again));
    StatusOr<std::string> a = read_file(path);
    StatusOr<std::string> b = read_file(again);
    if (!a.ok()) return fail(a.status());
    if (!b.ok()) return fail(b.status());
    std::filesystem::remove(again, ec);
    EncodeOptions lossless;
    lossless.codec = CodecId::kSpblf;
    lossless.mode = CodingMode::kLossless;
    StatusOr<std::vector<std::uint8_t>> packed = encode_clip(*back, lossless);
    if (!packed.ok()) return fail(at_path(path, packed.status()));
    StatusOr<Clip> unpacked = decode_stream(packed->data(), packed->size());
    if (!unpacked.ok()) return fail(at_path(path, unpacked.status()));
    EncodeOptions bounded;  // IKBP, max-error mode at the default bound
    EncodeReport report;
    StatusOr<std::vector<std::uint8_t>> lossy = encode_clip(*back, bounded, &report);
    if (!lossy.ok()) return fail(at_path(path, lossy.status()));
    const bool exact = same_values(s.clip, *back) && *a == *b && back->skeleton.same_as(s.clip.skeleton) &&
                       back->position_rule == s.clip.position_rule && same_values(*unpacked, *back);
    const double bound = kDefaultMaxErrorFraction * skeleton_height(*back);
    failures += exact && std::max(report.max_position_error, report.max_shell_error) <= bound ? 0 : 1;
    std::printf("%-14s %7d %7d %9d %9.2f %10zu %8s %10zu %10zu %10.4f %10.4f  %s\n", s.name.c_str(), back->frames,
                back->skeleton.joint_count(), back->channel_count(), skeleton_height(*back), a->size(),
                position_rule_name(back->position_rule), packed->size(), lossy->size(), bound,
                std::max(report.max_position_error, report.max_shell_error), exact ? "exact" : "MISMATCH");
  }
  std::printf("wrote %s/*.bvh\n", dir.c_str());
  if (failures != 0) return kExitFailure;
  const int rc = demo_library(dir, written);
  if (rc == 0) std::printf("\nbrowse the demo library: motion serve %s/library.db\n", dir.c_str());
  return rc;
}

}  // namespace motion::cli
