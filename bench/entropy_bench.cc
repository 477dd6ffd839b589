// The residual coders' speed: residuals per second decoded and encoded on one
// core, for Laplacian residuals of a few scales (the shapes the codecs code):
// coder 0, the adaptive binary range coder, and coder 1, static-table rANS
// (docs/format.md 15.2), each with contexts chosen by the previous residual.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "entropy/range_decoder.h"
#include "entropy/range_encoder.h"
#include "entropy/rans_decoder.h"
#include "entropy/rans_encoder.h"
#include "entropy/residual_decoder.h"
#include "entropy/residual_encoder.h"

namespace {

using namespace motion::entropy;

std::vector<std::int64_t> residuals(double scale) {
  std::mt19937_64 rng(42);
  std::exponential_distribution<double> e(1.0 / scale);
  std::bernoulli_distribution sign(0.5);
  std::vector<std::int64_t> v(1 << 20);
  for (auto& x : v) {
    const double m = std::floor(e(rng) + 0.5);
    x = static_cast<std::int64_t>(sign(rng) ? -m : m);
  }
  return v;
}

std::vector<std::uint8_t> encode(const std::vector<std::int64_t>& v) {
  RangeEncoder enc;
  std::vector<ResidualModel> m(kResidualBuckets);
  int b = 0;
  for (std::int64_t x : v) {
    encode_residual(enc, m[static_cast<std::size_t>(b)], x);
    b = residual_bucket(x);
  }
  return enc.finish();
}

void BM_DecodeResiduals(benchmark::State& state) {
  const std::vector<std::int64_t> v = residuals(static_cast<double>(state.range(0)) / 10.0);
  const std::vector<std::uint8_t> bytes = encode(v);
  for (auto _ : state) {
    RangeDecoder dec(bytes.data(), bytes.size());
    std::vector<ResidualModel> m(kResidualBuckets);
    int b = 0;
    std::int64_t sum = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::int64_t x = decode_residual(dec, m[static_cast<std::size_t>(b)]);
      b = residual_bucket(x);
      sum += x;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(v.size()));
  state.counters["bits_per_residual"] = 8.0 * static_cast<double>(bytes.size()) / static_cast<double>(v.size());
}

void BM_EncodeResiduals(benchmark::State& state) {
  const std::vector<std::int64_t> v = residuals(static_cast<double>(state.range(0)) / 10.0);
  for (auto _ : state) benchmark::DoNotOptimize(encode(v));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(v.size()));
}

// Coder 1 with the wavelet chunks' context rule: 3 groups of the previous residual's bucket.
int rans_context(std::int64_t x) {
  const int b = residual_bucket(x);
  return b == 0 ? 0 : (b <= 2 ? 1 : 2);
}

std::vector<std::uint8_t> rans_encode(const std::vector<std::int64_t>& v) {
  RansEncoder enc(3);
  int c = 0;
  for (std::int64_t x : v) {
    enc.encode(c, x);
    c = rans_context(x);
  }
  return enc.finish();
}

void BM_RansDecodeResiduals(benchmark::State& state) {
  const std::vector<std::int64_t> v = residuals(static_cast<double>(state.range(0)) / 10.0);
  const std::vector<std::uint8_t> bytes = rans_encode(v);
  for (auto _ : state) {
    RansDecoder dec;
    if (!dec.open(bytes.data(), bytes.size(), 0, 3).ok()) state.SkipWithError("open failed");
    int c = 0;
    std::int64_t sum = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::int64_t x = dec.decode(c);
      c = rans_context(x);
      sum += x;
    }
    if (!dec.finish().ok()) state.SkipWithError("decode failed");
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(v.size()));
  state.counters["bits_per_residual"] = 8.0 * static_cast<double>(bytes.size()) / static_cast<double>(v.size());
}

void BM_RansEncodeResiduals(benchmark::State& state) {
  const std::vector<std::int64_t> v = residuals(static_cast<double>(state.range(0)) / 10.0);
  for (auto _ : state) benchmark::DoNotOptimize(rans_encode(v));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(v.size()));
}

// Scales 0.5, 2, 20 (in tenths).
BENCHMARK(BM_DecodeResiduals)->Arg(5)->Arg(20)->Arg(200);
BENCHMARK(BM_EncodeResiduals)->Arg(5)->Arg(20)->Arg(200);
BENCHMARK(BM_RansDecodeResiduals)->Arg(5)->Arg(20)->Arg(200);
BENCHMARK(BM_RansEncodeResiduals)->Arg(5)->Arg(20)->Arg(200);

}  // namespace

BENCHMARK_MAIN();
