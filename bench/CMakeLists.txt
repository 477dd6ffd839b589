# Benchmarks (Google Benchmark, Debian's libbenchmark-dev). Output: build/bin.
# The corpus directory is compiled in (MOTION_BENCH_CORPUS_DIR) and can be
# overridden with the environment variable MOTION_CORPUS_DIR.
set(MOTION_BENCH_CORPUS_DIR "${PROJECT_SOURCE_DIR}/../shared/corpus" CACHE PATH "Corpus read by the benchmarks")

add_executable(motion_bench_bvh bvh_bench.cc)
target_compile_definitions(motion_bench_bvh PRIVATE MOTION_BENCH_CORPUS_DIR="${MOTION_BENCH_CORPUS_DIR}")
target_link_libraries(motion_bench_bvh PRIVATE motion_codec motion_warnings benchmark::benchmark)

add_executable(motion_bench_entropy entropy_bench.cc)
target_include_directories(motion_bench_entropy PRIVATE ${PROJECT_SOURCE_DIR}/codec/src)
target_compile_definitions(motion_bench_entropy PRIVATE MOTION_ENCODER_SIDE)
target_link_libraries(motion_bench_entropy PRIVATE motion_codec motion_warnings benchmark::benchmark)

add_executable(motion_bench_decode decode_bench.cc)
target_compile_definitions(motion_bench_decode PRIVATE MOTION_BENCH_CORPUS_DIR="${MOTION_BENCH_CORPUS_DIR}")
target_link_libraries(motion_bench_decode PRIVATE motion_codec motion_warnings benchmark::benchmark PkgConfig::ZSTD)
