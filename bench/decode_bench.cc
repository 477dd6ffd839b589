// Decode throughput per codec and mode, with and without coder 1 (the
// static-table rANS coder, docs/format.md 15.2), beside zstd -d of the same
// clips' BVH text, in one run: frames per second (items_per_second) of whole
// decodes of every stream of a set.
//
//   build/bin/motion_bench_decode [--benchmark_filter=...]
//
// Sets: bandai1 (every MOTION_BENCH_STRIDE-th clip, default 6, sorted by name)
// and cmu/01_01. Streams are encoded once at start-up: FKBC and DWT at their
// default bound, each chunk by the smaller coder ("smaller") and by coder 1
// ("rans", --favour-speed); SPBLF lossless the same two ways (docs/format.md
// 15.4). MOTION_BENCH_ONLY=text encodes (and registers) only the configs whose
// name holds the text, since encoding every set at start-up takes minutes.
// zstd: ZSTD_decompress of each clip's text compressed at level 19.
#include <benchmark/benchmark.h>
#include <zstd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "motion/bvh.h"
#include "motion/codec.h"

namespace {

std::string corpus_dir() {
  const char* env = std::getenv("MOTION_CORPUS_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(MOTION_BENCH_CORPUS_DIR);
}

struct Set {
  std::string name;
  std::vector<std::string> texts;
  std::vector<motion::Clip> clips;
  std::int64_t frames = 0;
};

std::vector<Set> load_sets() {
  namespace fs = std::filesystem;
  const fs::path root(corpus_dir());
  const char* s = std::getenv("MOTION_BENCH_STRIDE");
  const std::size_t stride = s != nullptr && std::atoi(s) > 0 ? static_cast<std::size_t>(std::atoi(s)) : 6;
  std::vector<Set> out;
  std::vector<std::string> bandai;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root / "bandai1", ec)) {
    if (e.path().extension() == ".bvh") bandai.push_back(e.path().string());
  }
  std::sort(bandai.begin(), bandai.end());
  std::vector<std::string> picked;
  for (std::size_t i = 0; i < bandai.size(); i += stride) picked.push_back(bandai[i]);
  const std::vector<std::pair<std::string, std::vector<std::string>>> sets = {
      {"bandai1", picked}, {"cmu_01_01", {(root / "cmu" / "01_01.bvh").string()}}};
  for (const auto& [name, files] : sets) {
    Set set{name, {}, {}, 0};
    for (const std::string& f : files) {
      auto text = motion::read_file(f);
      if (!text.ok()) continue;
      auto clip = motion::parse_bvh(*text, f);
      if (!clip.ok()) continue;
      set.frames += clip->frames;
      set.texts.push_back(std::move(text).value());
      set.clips.push_back(std::move(clip).value());
    }
    if (!set.clips.empty()) out.push_back(std::move(set));
  }
  return out;
}

using Stream = std::vector<std::uint8_t>;

void decode_all(benchmark::State& state, const std::vector<Stream>& streams, std::int64_t frames) {
  for (auto _ : state) {
    for (const Stream& s : streams) {
      motion::StatusOr<motion::Clip> c = motion::decode_stream(s.data(), s.size());
      if (!c.ok()) {
        state.SkipWithError(c.status().message().c_str());
        return;
      }
      benchmark::DoNotOptimize(c->values.data());
    }
  }
  std::int64_t bytes = 0;
  std::int64_t rans = 0;
  std::int64_t chunks = 0;
  for (const Stream& s : streams) {
    bytes += static_cast<std::int64_t>(s.size());
    motion::StatusOr<motion::StreamInfo> info = motion::read_stream_info(s.data(), s.size());
    if (!info.ok()) continue;
    for (const motion::ChunkInfo& c : info->chunks) rans += c.coder;
    chunks += static_cast<std::int64_t>(info->chunks.size());
  }
  state.SetItemsProcessed(state.iterations() * frames);
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["rans_chunks"] = static_cast<double>(rans);
  state.counters["chunks"] = static_cast<double>(chunks);
}

void zstd_all(benchmark::State& state, const std::vector<Stream>& packed, const std::vector<std::size_t>& sizes,
              std::int64_t frames) {
  std::vector<char> out(*std::max_element(sizes.begin(), sizes.end()));
  for (auto _ : state) {
    for (std::size_t i = 0; i < packed.size(); ++i) {
      const std::size_t n = ZSTD_decompress(out.data(), out.size(), packed[i].data(), packed[i].size());
      if (ZSTD_isError(n) || n != sizes[i]) {
        state.SkipWithError("zstd failed");
        return;
      }
      benchmark::DoNotOptimize(out.data());
    }
  }
  std::int64_t bytes = 0;
  for (const Stream& p : packed) bytes += static_cast<std::int64_t>(p.size());
  state.SetItemsProcessed(state.iterations() * frames);
  state.counters["bytes"] = static_cast<double>(bytes);
}

struct Config {
  const char* name;
  motion::CodecId codec;
  motion::CodingMode mode;
  bool favour_speed;
};

const Config kConfigs[] = {
    {"fkbc_max_error/smaller", motion::CodecId::kFkbc, motion::CodingMode::kMaxError, false},
    {"fkbc_max_error/rans", motion::CodecId::kFkbc, motion::CodingMode::kMaxError, true},
    {"dwt_max_error/smaller", motion::CodecId::kDwt, motion::CodingMode::kMaxError, false},
    {"dwt_max_error/rans", motion::CodecId::kDwt, motion::CodingMode::kMaxError, true},
    {"spblf_lossless/smaller", motion::CodecId::kSpblf, motion::CodingMode::kLossless, false},
    {"spblf_lossless/rans", motion::CodecId::kSpblf, motion::CodingMode::kLossless, true},
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  static const std::vector<Set> sets = load_sets();
  if (sets.empty()) {
    std::fprintf(stderr, "motion_bench_decode: no corpus under %s\n", corpus_dir().c_str());
    return 1;
  }
  static std::vector<std::vector<Stream>> keep;
  keep.reserve(sets.size() * (std::size(kConfigs) + 1));
  const char* only = std::getenv("MOTION_BENCH_ONLY");
  for (const Set& set : sets) {
    for (const Config& c : kConfigs) {
      if (only != nullptr && std::string(c.name).find(only) == std::string::npos) continue;
      std::vector<Stream> streams;
      for (const motion::Clip& clip : set.clips) {
        motion::EncodeOptions o;
        o.codec = c.codec;
        o.mode = c.mode;
        o.favour_speed = c.favour_speed;
        motion::StatusOr<Stream> s = motion::encode_clip(clip, o);
        if (s.ok()) streams.push_back(std::move(s).value());
      }
      keep.push_back(std::move(streams));
      const std::vector<Stream>* ref = &keep.back();
      const std::int64_t frames = set.frames;
      benchmark::RegisterBenchmark((std::string("decode/") + set.name + "/" + c.name).c_str(),
                                   [ref, frames](benchmark::State& st) { decode_all(st, *ref, frames); })
          ->Unit(benchmark::kMillisecond);
    }
    std::vector<Stream> packed;
    std::vector<std::size_t> sizes;
    for (const std::string& t : set.texts) {
      Stream p(ZSTD_compressBound(t.size()));
      p.resize(ZSTD_compress(p.data(), p.size(), t.data(), t.size(), 19));
      packed.push_back(std::move(p));
      sizes.push_back(t.size());
    }
    keep.push_back(std::move(packed));
    const std::vector<Stream>* ref = &keep.back();
    static std::vector<std::vector<std::size_t>> keep_sizes;
    keep_sizes.reserve(sets.size());
    keep_sizes.push_back(sizes);
    const std::vector<std::size_t>* sz = &keep_sizes.back();
    const std::int64_t frames = set.frames;
    benchmark::RegisterBenchmark((std::string("zstd_d/") + set.name).c_str(), [ref, sz, frames](benchmark::State& st) {
      zstd_all(st, *ref, *sz, frames);
    })->Unit(benchmark::kMillisecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
