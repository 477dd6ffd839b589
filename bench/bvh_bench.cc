// BVH reader and writer throughput over the whole corpus.
//
//   build/bin/motion_bench_bvh [--benchmark_filter=...]
//
// Every corpus file is loaded into memory first, so the timings cover parsing
// (bytes of BVH text per second) and formatting (bytes of text produced per
// second) only, never disk reads. Targets (issue): parse >= 150 MB/s, write
// >= 100 MB/s on one core. BM_Refuse*: the reader's refusals of hostile input.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "motion/bvh.h"

namespace {

std::string corpus_dir() {
  const char* env = std::getenv("MOTION_CORPUS_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(MOTION_BENCH_CORPUS_DIR);
}

struct Corpus {
  std::vector<std::string> names;
  std::vector<std::string> texts;
  std::vector<motion::Clip> clips;
  std::int64_t text_bytes = 0;
  std::int64_t written_bytes = 0;
  std::string error;
};

const Corpus& corpus() {
  static const Corpus c = [] {
    Corpus k;
    std::error_code ec;
    std::filesystem::path dir(corpus_dir());
    if (!std::filesystem::is_directory(dir, ec)) {
      k.error = "corpus not found at " + dir.string();
      return k;
    }
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
      if (e.is_regular_file() && e.path().extension() == ".bvh") k.names.push_back(e.path().string());
    }
    std::sort(k.names.begin(), k.names.end());
    for (const std::string& n : k.names) {
      auto text = motion::read_file(n);
      if (!text.ok()) {
        k.error = text.status().message();
        return k;
      }
      auto clip = motion::parse_bvh(*text, n);
      if (!clip.ok()) {
        k.error = clip.status().message();
        return k;
      }
      k.text_bytes += static_cast<std::int64_t>(text->size());
      k.written_bytes += static_cast<std::int64_t>(motion::format_bvh(*clip).size());
      k.texts.push_back(std::move(text).value());
      k.clips.push_back(std::move(clip).value());
    }
    if (k.texts.empty()) k.error = "no .bvh file under " + dir.string();
    return k;
  }();
  return c;
}

// parse_bvh over every corpus file, one pass per iteration.
void BM_ParseCorpus(benchmark::State& state) {
  const Corpus& c = corpus();
  if (!c.error.empty()) {
    state.SkipWithError(c.error.c_str());
    return;
  }
  bool failed = false;
  for (auto _ : state) {
    for (std::size_t i = 0; i < c.texts.size() && !failed; ++i) {
      auto clip = motion::parse_bvh(c.texts[i], c.names[i]);
      if (!clip.ok()) {
        state.SkipWithError(clip.status().message().c_str());
        failed = true;
      } else {
        benchmark::DoNotOptimize(clip->values.data());
      }
    }
    if (failed) break;
  }
  if (failed) return;
  state.SetBytesProcessed(state.iterations() * c.text_bytes);
  state.counters["files"] = static_cast<double>(c.texts.size());
}
BENCHMARK(BM_ParseCorpus)->Unit(benchmark::kMillisecond);

// format_bvh of every parsed clip; bytes = text produced.
void BM_FormatCorpus(benchmark::State& state) {
  const Corpus& c = corpus();
  if (!c.error.empty()) {
    state.SkipWithError(c.error.c_str());
    return;
  }
  for (auto _ : state) {
    for (const motion::Clip& clip : c.clips) {
      std::string text = motion::format_bvh(clip);
      benchmark::DoNotOptimize(text.data());
    }
  }
  state.SetBytesProcessed(state.iterations() * c.written_bytes);
  state.counters["files"] = static_cast<double>(c.clips.size());
}
BENCHMARK(BM_FormatCorpus)->Unit(benchmark::kMillisecond);

// The largest single file, parsed and written (one clip's view of the same).
std::size_t largest() {
  const Corpus& c = corpus();
  std::size_t best = 0;
  for (std::size_t i = 1; i < c.texts.size(); ++i) {
    if (c.texts[i].size() > c.texts[best].size()) best = i;
  }
  return best;
}

void BM_ParseLargest(benchmark::State& state) {
  const Corpus& c = corpus();
  if (!c.error.empty()) {
    state.SkipWithError(c.error.c_str());
    return;
  }
  const std::size_t i = largest();
  for (auto _ : state) {
    auto clip = motion::parse_bvh(c.texts[i], c.names[i]);
    benchmark::DoNotOptimize(clip.ok());  // every corpus file parsed when loaded
    benchmark::DoNotOptimize(clip->values.data());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(c.texts[i].size()));
  state.SetLabel(std::filesystem::path(c.names[i]).filename().string());
}
BENCHMARK(BM_ParseLargest)->Unit(benchmark::kMillisecond);

void BM_FormatLargest(benchmark::State& state) {
  const Corpus& c = corpus();
  if (!c.error.empty()) {
    state.SkipWithError(c.error.c_str());
    return;
  }
  const std::size_t i = largest();
  std::int64_t bytes = 0;
  for (auto _ : state) {
    std::string text = motion::format_bvh(c.clips[i]);
    bytes = static_cast<std::int64_t>(text.size());
    benchmark::DoNotOptimize(text.data());
  }
  state.SetBytesProcessed(state.iterations() * bytes);
  state.SetLabel(std::filesystem::path(c.names[i]).filename().string());
}
BENCHMARK(BM_FormatLargest)->Unit(benchmark::kMillisecond);

// Refusals of hostile input (tests/codec/bvh/bvh_malformed_test.cc bounds their work by
// allocation counts; their time is measured here). No corpus needed.
void BM_RefuseDeepNesting(benchmark::State& state) {
  // ROOT then 100,000 nested JOINTs: refused at depth 256.
  std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int i = 1; i <= 100000; ++i) text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int i = 0; i <= 100000; ++i) text += "}\n";
  text += "MOTION\nFrames: 1\nFrame Time: 1\n";
  for (auto _ : state) {
    motion::StatusOr<motion::Clip> clip = motion::parse_bvh(text, "deep.bvh");
    if (clip.ok()) state.SkipWithError("parsed");
    benchmark::DoNotOptimize(clip);
  }
}
BENCHMARK(BM_RefuseDeepNesting)->Unit(benchmark::kMicrosecond);

void BM_RefuseFrameClaim(benchmark::State& state) {
  // Two rows under a huge Frames line: 10^12 (over the limit) or 2^31-1 (not backed).
  const std::string claim = state.range(0) == 0 ? "1000000000000" : "2147483647";
  const std::string text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
      "Yrotation\n  End Site\n  {\n    OFFSET 0 5 0\n  }\n}\nMOTION\nFrames: " +
      claim + "\nFrame Time: 0.033333\n0 90 0 1 2 3\n0 90 0 1 2 3\n";
  for (auto _ : state) {
    motion::StatusOr<motion::Clip> clip = motion::parse_bvh(text, "claim.bvh");
    if (clip.ok()) state.SkipWithError("parsed");
    benchmark::DoNotOptimize(clip);
  }
  state.SetLabel("Frames: " + claim);
}
BENCHMARK(BM_RefuseFrameClaim)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
