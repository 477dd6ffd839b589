# libFuzzer targets (docs/reliability.md, "Fuzzing"). Configured by the top
# CMakeLists.txt only with -DMOTION_FUZZ=ON and clang, which also compiles
# everything with -fsanitize=fuzzer-no-link,address,undefined:
#
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DMOTION_FUZZ=ON \
#     -DMOTION_BUILD_TESTS=OFF -DMOTION_BUILD_BENCHMARKS=OFF
#   cmake --build build-fuzz --target motion_fuzzers && ctest --test-dir build-fuzz -L fuzz
set(MOTION_CORPUS_DIR "${PROJECT_SOURCE_DIR}/../shared/corpus" CACHE PATH "The shared motion corpus")

# The extension compiled into the SQL fuzzers with SQLITE_CORE: sql_support.h's
# SQLITE_EXTENSION_INIT3 (and motion_extension.cc's INIT1/INIT2) are then
# empty, so the extension calls libsqlite3 directly and the fuzzer registers
# it with sqlite3_motion_init(db, ...) instead of loading motion.so.
file(GLOB MOTION_FUZZ_EXTENSION_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/extension/*.cc)
add_library(motion_extension_core STATIC ${MOTION_FUZZ_EXTENSION_SOURCES})
target_compile_definitions(motion_extension_core PUBLIC SQLITE_CORE)
target_include_directories(motion_extension_core PUBLIC ${SQLITE3_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/extension)
target_link_libraries(motion_extension_core PUBLIC motion_codec motion_report PkgConfig::SQLITE3
                      PRIVATE motion_warnings)

# One program per target: fuzz_<name>.cc. Per target: libFuzzer flags for
# every run (ctest and scripts/fuzz): input size, per-input timeout, dictionary.
set(MOTION_FUZZ_TARGETS bvh stream roundtrip sql library)
set(flags_bvh -max_len=16384 -timeout=10 -dict=${CMAKE_CURRENT_SOURCE_DIR}/bvh.dict)
set(flags_stream -max_len=32768 -timeout=10)
set(flags_roundtrip -max_len=1024 -timeout=30)
set(flags_sql -max_len=16384 -timeout=20 -dict=${CMAKE_CURRENT_SOURCE_DIR}/sql.dict)
set(flags_library -max_len=2048 -timeout=20)

add_executable(fuzz_seeds fuzz_seeds.cc)
target_link_libraries(fuzz_seeds PRIVATE motion_codec motion_warnings)
add_custom_target(motion_fuzzers)
add_dependencies(motion_fuzzers fuzz_seeds)

set(seeds_dir ${CMAKE_BINARY_DIR}/fuzz-seeds)
add_test(NAME fuzz_seeds COMMAND fuzz_seeds ${seeds_dir} ${MOTION_CORPUS_DIR})
set_tests_properties(fuzz_seeds PROPERTIES LABELS fuzz FIXTURES_SETUP fuzz_seeds)

foreach(t ${MOTION_FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cc)
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/codec/src)
  target_compile_definitions(fuzz_${t} PRIVATE MOTION_ENCODER_SIDE)
  target_link_libraries(fuzz_${t} PRIVATE motion_codec motion_report motion_warnings)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  add_dependencies(motion_fuzzers fuzz_${t})
  # 30 s by default (CI); MOTION_FUZZ_SECONDS overrides it (scripts/fuzz).
  add_test(NAME fuzz_${t}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${t}> ${seeds_dir}/${t}
                   ${CMAKE_BINARY_DIR}/fuzz-work/${t} ${CMAKE_BINARY_DIR}/crashes/${t} 30 ${flags_${t}})
  set_tests_properties(fuzz_${t} PROPERTIES LABELS fuzz FIXTURES_REQUIRED fuzz_seeds)
endforeach()
target_link_libraries(fuzz_sql PRIVATE motion_extension_core)
target_link_libraries(fuzz_library PRIVATE motion_extension_core)
