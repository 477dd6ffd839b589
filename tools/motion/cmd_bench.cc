// motion bench rd PATH... [--codec ikbp,spblf] [--steps S,...] [--max-errors E,...]
// motion bench archive PATH...
// motion bench plot CSV OUT.png
//
// rd: one CSV row per clip, codec and setting: rate, entropy, errors and speed.
// archive: lossless against xz -9e and zstd -19 on the same files, side by
// side in one run, decode speed against zstd -d, and the encode time of the
// step modes (IKBP and SPBLF at --step S, default 0.2), from the BVH text as xz;
// then FKBC at its default bound, decoded whole, with each chunk's smaller
// coder and with every chunk by coder 1 (--favour-speed), bytes and seconds.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "bench_plot.h"
#include "cli.h"
#include "cli_progress.h"
#include "library_db.h"
#include "motion/kinematics.h"
#include "motion/metrics.h"

namespace motion::cli {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Every .bvh file under the paths (folders recursively), sorted.
StatusOr<std::vector<std::string>> collect(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const std::string& p : paths) {
    std::error_code ec;
    if (std::filesystem::is_directory(p, ec)) {
      for (const auto& e : std::filesystem::recursive_directory_iterator(p, ec)) {
        if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path().string());
      }
    } else if (std::filesystem::is_regular_file(p, ec)) {
      files.push_back(p);
    } else {
      return Status(ErrorCode::kIo, p + ": no such file or folder");
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// One encode and one decode, timed.
struct RoundTrip {
  std::vector<std::uint8_t> bytes;
  Clip back;
  double encode_s = 0.0;
  double decode_s = 0.0;
};

StatusOr<RoundTrip> timed_round_trip(const Clip& clip, const EncodeOptions& o, const std::string& path) {
  RoundTrip rt;
  const Clock::time_point t0 = Clock::now();
  StatusOr<std::vector<std::uint8_t>> bytes = encode_clip(clip, o, nullptr);
  rt.encode_s = seconds_since(t0);
  if (!bytes.ok()) return at_path(path, bytes.status());
  rt.bytes = std::move(bytes).value();
  const Clock::time_point t1 = Clock::now();
  StatusOr<Clip> back = decode_stream(rt.bytes.data(), rt.bytes.size());
  rt.decode_s = seconds_since(t1);
  if (!back.ok()) return at_path(path, back.status());
  rt.back = std::move(back).value();
  return rt;
}

int rotation_channel_count(const Skeleton& sk) {
  int n = 0;
  for (const Node& node : sk.nodes)
    n += static_cast<int>(std::count_if(node.channels.begin(), node.channels.end(), is_rotation));
  return std::max(n, 1);
}

// For progressive streams: the share of the bytes a level-L decode reads, and
// how much faster it is than the whole decode (`full_s`); empty otherwise.
struct LevelFigures {
  std::string byte_fraction;
  std::string speedup;
};

LevelFigures level_figures(const std::vector<std::uint8_t>& bytes, int level, double full_s) {
  LevelFigures out;
  StatusOr<StreamInfo> info = read_stream_info(bytes.data(), bytes.size());
  if (!info.ok() || info->levels < level) return out;
  const std::size_t need = info->level_bytes[static_cast<std::size_t>(level)];
  // Best of 5 for both, the whole decode timed again beside it.
  double level_s = 1e30;
  double whole_s = full_s;
  for (int i = 0; i < 5; ++i) {
    Clock::time_point t0 = Clock::now();
    StatusOr<Clip> c = decode_stream_level(bytes.data(), need, level, 0, info->frames - 1);
    level_s = std::min(level_s, seconds_since(t0));
    if (!c.ok()) return out;
    t0 = Clock::now();
    StatusOr<Clip> w = decode_stream(bytes.data(), bytes.size());
    whole_s = std::min(whole_s, seconds_since(t0));
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", static_cast<double>(need) / static_cast<double>(bytes.size()));
  out.byte_fraction = buf;
  std::snprintf(buf, sizeof buf, "%.3f", whole_s / std::max(level_s, 1e-9));
  out.speedup = buf;
  return out;
}

int bench_rd(const Args& args, const std::vector<std::string>& files) {
  std::vector<CodecId> codecs;
  for (const std::string& name : split_list(args.get("--codec", "ikbp,spblf"))) {
    CodecId c;
    if (!parse_codec_name(name, &c)) return fail(Status(ErrorCode::kInvalidArgument, "unknown codec '" + name + "'"));
    codecs.push_back(c);
  }
  struct Setting {
    CodingMode mode;
    double value;
  };
  std::vector<Setting> settings;
  std::vector<double> steps;
  std::vector<double> bounds;
  std::string error;
  if (!parse_number_list(args, "--steps", args.has("--max-errors") ? "" : "0.05,0.1,0.2,0.5,1,2", &steps, &error) ||
      !parse_number_list(args, "--max-errors", "", &bounds, &error)) {
    return fail(Status(ErrorCode::kInvalidArgument, error));
  }
  for (double s : steps) settings.push_back({CodingMode::kStep, s});
  for (double e : bounds) settings.push_back({CodingMode::kMaxError, e});
  std::printf(
      "clip,codec,mode,setting,frames,joints,bytes,bits_per_value,bits_per_angle,entropy_bits_per_value,"
      "bits_per_joint_frame,mean_position_error,max_position_error,max_shell_error,mean_angle_error,encode_fps,"
      "decode_fps,level3_byte_fraction,level3_speedup\n");
  ProgressBar bar(files.size(), "files", show_progress());
  std::size_t done = 0;
  for (const std::string& path : files) {
    bar.update(done++);
    StatusOr<Clip> clip = load_bvh(args, path);
    if (!clip.ok()) return fail(clip.status());
    for (CodecId codec : codecs) {
      for (const Setting& st : settings) {
        EncodeOptions o;
        o.codec = codec;
        o.mode = st.mode;
        o.step = st.value;
        o.max_error = st.value;
        EncodeReport rep;
        StatusOr<RoundTrip> rt = timed_round_trip(*clip, o, path);
        if (!rt.ok()) return fail(rt.status());
        const std::vector<std::uint8_t>* bytes = &rt->bytes;
        const double enc = rt->encode_s;
        const double dec = rt->decode_s;
        StatusOr<ErrorReport> err = compare_clips(*clip, rt->back, kDefaultShellFraction * skeleton_height(*clip));
        if (!err.ok()) return fail(err.status());
        StatusOr<std::vector<std::uint8_t>> again = encode_clip(*clip, o, &rep);  // for the entropy figure
        if (!again.ok()) return fail(again.status());
        const double values = static_cast<double>(clip->frames) * clip->channel_count();
        const double angles = static_cast<double>(clip->frames) * rotation_channel_count(clip->skeleton);
        const double joint_frames = static_cast<double>(clip->frames) * clip->skeleton.joint_count();
        const double bits = 8.0 * static_cast<double>(bytes->size());
        const LevelFigures l3 = level_figures(*bytes, 3, dec);
        bar.clear();
        std::printf("%s,%s,%s,%g,%d,%d,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s,%s\n",
                    std::filesystem::path(path).filename().c_str(), codec_name(codec), mode_name(st.mode), st.value,
                    clip->frames, clip->skeleton.joint_count(), bytes->size(), bits / values, bits / angles,
                    rep.entropy_bits_per_value, bits / joint_frames, err->mean_position_error, err->max_position_error,
                    err->max_shell_error, err->mean_angle_error, clip->frames / enc, clip->frames / dec,
                    l3.byte_fraction.c_str(), l3.speedup.c_str());
      }
    }
  }
  bar.update(done);
  bar.finish();
  return 0;
}

int bench_archive(const Args& args, const std::vector<std::string>& files) {
  double step = 0.2;
  std::string error;
  if (args.has("--step") && !parse_number_option(args, "--step", &step, &error)) {
    return fail(Status(ErrorCode::kInvalidArgument, error));
  }
  if (!(step > 0)) return fail(Status(ErrorCode::kInvalidArgument, "--step must be above 0"));
  std::printf(
      "file,bvh_bytes,motion_bytes,xz_bytes,zstd_bytes,motion_vs_xz,motion_encode_s,xz_encode_s,"
      "zstd_encode_s,motion_decode_s,zstd_decode_s,ikbp_step_encode_s,spblf_step_encode_s,frames,fkbc_bytes,"
      "fkbc_decode_s,fkbc_rans_bytes,fkbc_rans_decode_s\n");
  std::size_t total[4] = {0, 0, 0, 0};
  double times[7] = {0, 0, 0, 0, 0, 0, 0};
  std::size_t fk_total[3] = {0, 0, 0};  // frames, bytes, rANS bytes
  double fk_times[2] = {0, 0};
  const std::string tmp = (std::filesystem::temp_directory_path() / "motion-bench-archive.zst").string();
  ProgressBar bar(files.size(), "files", show_progress());
  std::size_t done = 0;
  for (const std::string& path : files) {
    bar.update(done++);
    StatusOr<std::string> text = read_file(path);
    if (!text.ok()) return fail(text.status());
    const Clock::time_point t0 = Clock::now();
    StatusOr<Clip> clip = parse_bvh_text(args, path, *text);
    if (!clip.ok()) return fail(clip.status());
    const double parse_s = seconds_since(t0);
    EncodeOptions o;
    o.codec = CodecId::kSpblf;
    o.mode = CodingMode::kLossless;
    StatusOr<RoundTrip> rt = timed_round_trip(*clip, o, path);
    if (!rt.ok()) return fail(rt.status());
    const std::vector<std::uint8_t>* bytes = &rt->bytes;
    const double enc = parse_s + rt->encode_s;  // like xz, from the BVH text
    const double dec = rt->decode_s;
    double step_s[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      EncodeOptions so;
      so.codec = k == 0 ? CodecId::kIkbp : CodecId::kSpblf;
      so.mode = CodingMode::kStep;
      so.step = step;
      StatusOr<RoundTrip> srt = timed_round_trip(*clip, so, path);
      if (!srt.ok()) return fail(srt.status());
      step_s[k] = parse_s + srt->encode_s;
    }
    std::size_t fk_bytes[2] = {0, 0};
    double fk_s[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      EncodeOptions fo;
      fo.codec = CodecId::kFkbc;
      fo.favour_speed = k == 1;
      StatusOr<RoundTrip> frt = timed_round_trip(*clip, fo, path);
      if (!frt.ok()) return fail(frt.status());
      fk_bytes[k] = frt->bytes.size();
      fk_s[k] = frt->decode_s;
    }
    const auto xz = run_command("xz -9e -c " + shell_quote(path));
    const auto zs = run_command("zstd -19 -q -c " + shell_quote(path));
    run_command("zstd -19 -q -f -o " + shell_quote(tmp) + " " + shell_quote(path));
    const auto zd = run_command("zstd -d -q -c " + shell_quote(tmp));
    if (xz.second < 0 || zs.second < 0 || zd.second < 0)
      return fail(Status(ErrorCode::kIo, "xz or zstd failed on " + path));
    bar.clear();
    std::printf("%s,%zu,%zu,%zu,%zu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%zu,%.4f,%zu,%.4f\n",
                std::filesystem::path(path).filename().c_str(), text->size(), bytes->size(), xz.first, zs.first,
                static_cast<double>(bytes->size()) / static_cast<double>(xz.first), enc, xz.second, zs.second, dec,
                zd.second, step_s[0], step_s[1], clip->frames, fk_bytes[0], fk_s[0], fk_bytes[1], fk_s[1]);
    fk_total[0] += static_cast<std::size_t>(clip->frames);
    fk_total[1] += fk_bytes[0];
    fk_total[2] += fk_bytes[1];
    fk_times[0] += fk_s[0];
    fk_times[1] += fk_s[1];
    total[0] += text->size();
    total[1] += bytes->size();
    total[2] += xz.first;
    total[3] += zs.first;
    times[0] += enc;
    times[1] += xz.second;
    times[2] += zs.second;
    times[3] += dec;
    times[4] += zd.second;
    times[5] += step_s[0];
    times[6] += step_s[1];
  }
  std::filesystem::remove(tmp);
  bar.update(done);
  bar.finish();
  std::printf("TOTAL,%zu,%zu,%zu,%zu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%zu,%zu,%.4f,%zu,%.4f\n", total[0],
              total[1], total[2], total[3],
              total[2] ? static_cast<double>(total[1]) / static_cast<double>(total[2]) : 0.0, times[0], times[1],
              times[2], times[3], times[4], times[5], times[6], fk_total[0], fk_total[1], fk_times[0], fk_total[2],
              fk_times[1]);
  return 0;
}

}  // namespace

int run_bench(const Args& args) {
  const std::string& kind = args.positional[0];
  if (kind == "plot") return bench_plot(args);
  std::vector<std::string> paths(args.positional.begin() + 1, args.positional.end());
  if (kind != "rd" && kind != "archive" && kind != "library") {
    return usage_fail("bench", "unknown bench '" + kind + "' (rd, archive, library or plot)");
  }
  if (paths.empty()) return usage_fail("bench", "bench " + kind + " needs at least one PATH");
  StatusOr<std::vector<std::string>> files = collect(paths);
  if (!files.ok()) return fail(files.status());
  if (kind == "rd") return bench_rd(args, *files);
  if (kind == "archive") return bench_archive(args, *files);
  return bench_library(args, *files);
}

}  // namespace motion::cli
